/* bubblecast experiments: the whole chain of a design, as `bubblecast run` runs it: the cast,
 * the bend (scaling law and energy model over the default pressures), the design programs
 * of the goal, if any, and the free rod: the designed actuator when the goal designed one
 * (the fingers over their activation pressures; a target shape's segments from 0 to its
 * pressure), else the design's own actuator (its mold or network, if any) from 0 to 30 kPa.
 * Each stage is its own experiment (exp_bend.h, exp_rod.h, exp_program.h); a stage that
 * fails is recorded (its status and message) and the others still run. The life cycle is
 * experiment.h's. */
#ifndef BUBBLECAST_EXP_CHAIN_H
#define BUBBLECAST_EXP_CHAIN_H

#include "bubblecast/exp_bend.h"
#include "bubblecast/exp_program.h"
#include "bubblecast/exp_rod.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { BC_CHAIN_CAST = 0, BC_CHAIN_BEND = 1, BC_CHAIN_ROD = 2, BC_CHAIN_DESIGN = 3 };
#define BC_CHAIN_STAGES 4
/* "cast", "bend", "rod", "design" */
const char *bc_chain_stage_name(int stage);

typedef struct bc_exp_chain_def {
    const bc_design *design; ///< the design (borrowed; NULL: the default)
    int rod_pressure_points; ///< the rod stage's pressures (default 7)
    double rod_pressure_to;  ///< from 0 to this [Pa] (default 30 kPa)
    int rod_shapes;          ///< centerlines kept along the rod's loading path (default 0)
    bool program_curves;     ///< the fingers' angle curves (sequence.csv) (default false)
} bc_exp_chain_def;

typedef struct bc_exp_chain_result {
    bool ran[BC_CHAIN_STAGES];       ///< the design stage runs when the design has a goal
    int status[BC_CHAIN_STAGES];     ///< each stage's bc_status
    char message[BC_CHAIN_STAGES][1024]; ///< why a stage failed, "" else
    bc_exp_cast_result *cast;        ///< each stage's result (NULL if it failed on its input)
    bc_exp_bend_result *bend;
    bc_exp_rod_result *rod;
    bc_exp_program_result *program;
    bc_design *design;               ///< the design run (a copy, owned)
    bool rod_on_design;              ///< the rod stage ran the designed actuator (fingers
                                     ///< or a target shape's segments)
} bc_exp_chain_result;

void bc_exp_chain_def_init(bc_exp_chain_def *def);
/* BC_OK when every stage that ran succeeded, else the first failed stage's status (the
 * result holds them all; NULL only for bad input of the chain's own fields). The observer
 * hears each stage's events, and a stop ends the chain after that stage (BC_CANCELLED). */
int bc_exp_chain_run(const bc_exp_chain_def *def, const bc_observer *obs,
                     bc_exp_chain_result **out);
void bc_exp_chain_destroy(bc_exp_chain_result *r);
/* {"stages": [{"stage", "status", "message", "result"}...]}: the stages as run.json records
 * them, each result the stage's own serialisation. */
char *bc_exp_chain_json(const bc_exp_chain_result *r);

#ifdef __cplusplus
}
#endif
#endif
