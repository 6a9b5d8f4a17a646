/* bubblecast experiments: the modelling side of the paper's figures (Jones et al., Nature 599,
 * 229, 2021), with the paper's parameters, as `bubblecast figures` draws them:
 *
 *   2b  Eq. 1: the film h_i/R a bubble leaves against Ca (beta = 2.65), Bretherton's
 *       1.34 Ca^(2/3) and the saturation 1/beta, with Eq. 1's values of
 *       tests/data/film_thickness_eq1.csv;
 *   2c  the wall h(psi) of VPS-32 casts, tau_w = 300 s, R = 1.6, 2.4, 3.2 mm;
 *   2d  the membrane h_f against the waiting time (Eq. 2) and with the memory of h_i,
 *       R = 2.4 mm, with the 95 % band of the material's scatter (a Monte Carlo of
 *       BC_FIGURES_BAND_SAMPLES draws); and "2d_sample", h_f along a meter-long sample;
 *   3b  kappa R^2/h_f against P R/(G h_f): the scaling law (Eq. 3), the energy model and
 *       the FEM, VPS-16, R = 1.6 mm, h_f = 130, 165, 273 um;
 *   3d  the blocking force F L^2/B against kappa_n L: the linear beam and the elastica;
 *   4d  the hanging muscle's contraction l/L against P, VPS-16, R = 1.6 mm, L = 320 mm,
 *       h_f = 0.14, 0.17, 0.22 mm; 4e the same against (P/G)(R/h_f)^((alpha-1)/alpha);
 *   4f  force against elongation of the 0.17 mm muscle pulled at 20, 24, 28 kPa;
 *   stiffening  what it takes of the elastomer's law to reproduce Eq. 3: the FEM and the
 *       energy model on 3b's membranes with Gent and Ogden laws (G = 172 kPa), the fitted
 *       C and alpha of each (figures "stiffening", "stiffening_energy", "stiffening_jm").
 *       Not one of the paper's figures: it is not in BC_FIGURES_ALL, the default, and is
 *       asked for by its bit (about 20 s of FEM).
 *
 * Every figure calls the library: the cast figures its closed forms and casts, the
 * inflation and rod figures the bend and rod experiments (exp_bend.h, exp_rod.h) defined as
 * the bend and rod commands define them from their options. The parameters are the paper's
 * and stay constants of the experiment (src/experiment/figures_*.c name each where it is
 * used); the scatter assumed for 2d's band (the paper gives none) is BC_FIGURES_SD_*.
 *
 * The life cycle is experiment.h's. A figure is a plot's description (title, axes), its
 * series and bands (the data of the plot and of its CSV table), its checks (the numbers
 * docs/figures.md compares with the paper) and the entries of its checks (one per cast,
 * per model, per muscle, per pressure), with its status and message. The observer hears a
 * BC_EVENT_STEP of stage "figures" after each figure of the selection (4d and 4e, made from
 * the same runs, count as one step of two when both are selected; 2d and 2d_sample as one). */
#ifndef BUBBLECAST_EXP_FIGURES_H
#define BUBBLECAST_EXP_FIGURES_H

#include "bubblecast/experiment.h"

#include <stdbool.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The figures one can select, in the order they are made. */
enum {
    BC_FIGURES_2B = 0,
    BC_FIGURES_2C = 1,
    BC_FIGURES_2D = 2,
    BC_FIGURES_3B = 3,
    BC_FIGURES_3D = 4,
    BC_FIGURES_4D = 5,
    BC_FIGURES_4E = 6,
    BC_FIGURES_4F = 7,
    BC_FIGURES_STIFFENING = 8,
};
#define BC_FIGURES_COUNT 9
/* The paper's figures, the default selection. */
#define BC_FIGURES_ALL 0xFFu
/* Every figure one can select. */
#define BC_FIGURES_ANY 0x1FFu
/* "2b", "2c", "2d", "3b", "3d", "4d", "4e", "4f", "stiffening" ("unknown" out of range). */
const char *bc_figures_id(int figure);
/* The figure named id ("3d"), or -1. */
int bc_figures_find(const char *id);

/* The scatter assumed for 2d's band: standard deviations of mu0 (relative), of the cure
 * time tau_c [s], of the exponent n, of the density (relative) and of the radius [m]; the
 * draws of the band (seeded 1 for the waiting time, 2 along the sample, a gsl_rng of each
 * run's own: the band is the same on every run and every thread). */
#define BC_FIGURES_SD_MU0       0.1
#define BC_FIGURES_SD_CURE_TIME 20.0
#define BC_FIGURES_SD_EXPONENT  0.1
#define BC_FIGURES_SD_DENSITY   0.02
#define BC_FIGURES_SD_RADIUS    0.02e-3
#define BC_FIGURES_BAND_SAMPLES 2000

typedef struct bc_exp_figures_def {
    unsigned figures; ///< the selection: bits (1u << BC_FIGURES_*) (default BC_FIGURES_ALL)
} bc_exp_figures_def;

/* The limits of a figure's contents. */
#define BC_FIGURE_MAX_SERIES  12
#define BC_FIGURE_MAX_BANDS   2
#define BC_FIGURE_MAX_ENTRIES 9
#define BC_FIGURE_MAX_VALUES  8
#define BC_FIGURE_MAX_CHECKS  8
/* At most this many figures in a result: the eight of the paper's with 2d_sample, and the
 * three of stiffening. */
#define BC_FIGURES_MAX 12

/* A line or point set of a figure: on its plot (if plot), and in its table (if table) as the
 * rows "name,x,y[,z]". */
typedef struct bc_figure_series {
    char name[40];  ///< the table's series name ("eq1", "R_1.6mm", "fem_130um")
    char label[64]; ///< the legend's entry ("" for none)
    int n;          ///< points
    double *x, *y;  ///< in the figure's axes' units (the table header names them)
    double *z;      ///< the table's third column when it has one (3b: P [Pa]), else NULL
    int style;      ///< bc_plot_style (plot.h)
    int color;      ///< the palette's colour index
    bool plot;      ///< drawn on the plot
    bool table;     ///< written in the table
} bc_figure_series;

/* A band between lo and hi, shaded on the plot, its bounds in the table as the series
 * band_2.5 and band_97.5 (after the series). */
typedef struct bc_figure_band {
    char label[64];
    int n;
    double *x, *lo, *hi;
    int color;
} bc_figure_band;

typedef enum bc_figure_value_kind {
    BC_FIGURE_NUMBER = 0, ///< number (NaN: not computed, null in JSON)
    BC_FIGURE_TEXT = 1,   ///< text ("130um", "fem")
    BC_FIGURE_FLAGS = 2,  ///< BC_FLAG_* bits (their keys in JSON)
} bc_figure_value_kind;

/* A named value of a check or of an entry. The key is a static string. */
typedef struct bc_figure_value {
    const char *key;
    int kind; ///< bc_figure_value_kind
    double number;
    char text[24];
    unsigned flags;
} bc_figure_value;

typedef struct bc_figure_record {
    int count;
    bc_figure_value value[BC_FIGURE_MAX_VALUES];
} bc_figure_record;

typedef struct bc_figure {
    char name[24];     ///< "2b", ..., "2d_sample", "stiffening_energy": its files are
                       ///< fig<name>.svg/png/csv
    int figure;        ///< the selection it belongs to (BC_FIGURES_2D for 2d_sample)
    const char *shows; ///< what it shows, in a sentence (static)
    const char *title; ///< the plot's title, axes' labels (static)
    const char *xlabel, *ylabel;
    int xlog, ylog;    ///< logarithmic axes
    double xmin, xmax; ///< the axes' ranges (NaN: automatic)
    double ymin, ymax;
    const char *table_header; ///< "series,ca,h_i_over_R": the table's columns and units
    int columns;              ///< numeric columns of the table (2 or 3)
    int series_count;
    bc_figure_series series[BC_FIGURE_MAX_SERIES];
    int band_count;
    bc_figure_band band[BC_FIGURE_MAX_BANDS];
    /* the list opening the checks ("casts", "models", "muscles", "pressures"), or NULL */
    const char *entries_key;
    int entry_count;
    bc_figure_record entry[BC_FIGURE_MAX_ENTRIES];
    int check_count; ///< the checks after the list
    bc_figure_value check[BC_FIGURE_MAX_CHECKS];
    /* a record beside the checks ("scatter": 2d's assumed scatter), or NULL */
    const char *extra_key;
    bc_figure_record extra;
    int status;        ///< bc_status of its computation
    char message[512]; ///< why it failed, "" else
} bc_figure;

typedef struct bc_exp_figures_result {
    unsigned figures; ///< the selection run
    int done, total;  ///< steps of the selection done, and selected
    int count;        ///< figures made, in order
    bc_figure figure[BC_FIGURES_MAX];
    int status;        ///< the run's bc_status
    char message[512]; ///< why it stopped, "" else
} bc_exp_figures_result;

void bc_exp_figures_def_init(bc_exp_figures_def *def);
/* BC_OK when every figure succeeded, else the first failed figure's status, or BC_CANCELLED
 * when the observer stopped it (the result holds the figures made up to there; NULL only for
 * bad input of the definition). */
int bc_exp_figures_run(const bc_exp_figures_def *def, const bc_observer *obs,
                       bc_exp_figures_result **out);
void bc_exp_figures_destroy(bc_exp_figures_result *r);
/* The figure named name ("2d_sample") in r, or NULL. */
const bc_figure *bc_exp_figures_get(const bc_exp_figures_result *r, const char *name);

/* figures.json as `bubblecast figures` writes it: {"tool", "version", "paper", "figures":
 * [{"figure", "shows", "checks", ["scatter"], "files", "status"}...]} ("files" for the
 * figures made: fig<name>.svg, .png, .csv); free with bc_io_free; NULL out of memory. */
char *bc_exp_figures_json(const bc_exp_figures_result *r);
/* Figure k's table (fig<name>.csv) into f: "series,<columns>" then a row per point of each
 * tabled series and of each band's bounds, each value exact (%.17g), empty where not finite. */
int bc_exp_figures_csv(const bc_exp_figures_result *r, int k, FILE *f);

#ifdef __cplusplus
}
#endif
#endif
