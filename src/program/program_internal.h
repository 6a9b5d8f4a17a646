/* Internal interfaces of the programming module (program.h): the cast section of one
 * waiting time, shared by the target shape (shape.c) and the muscle (lift.c). Not
 * installed. */
#ifndef BC_PROGRAM_INTERNAL_H
#define BC_PROGRAM_INTERNAL_H

#include "bubblecast/program.h"
#include "bubblecast/section.h"

/* The base recipe cast with tau_w = wait_time: its section (bc_cast_run, the void's
 * outline, bc_section_from_outline). */
/* The base recipe checked as bc_cast_run would, but for its injection time. */
int program_check_base(const bc_cast_def *base);
int program_cast_section(const bc_cast_def *base, double wait_time, bc_section *section);

/* A message of "...; ...; " items: the last separator removed. */
void program_trim_message(char *message);

#endif
