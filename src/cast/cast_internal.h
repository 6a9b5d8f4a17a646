/* Internal interfaces between the stages of the casting model. Not installed. */
#ifndef BC_CAST_INTERNAL_H
#define BC_CAST_INTERNAL_H

#include "bubblecast/cast.h"

/* Fill r->n, r->psi[], r->h[] (samples of the matched profile over [0, pi], points
 * samples) from r->radius, the drained film r->film and the solved r->bath; may set BC_FLAG_VOID_OFF_CENTRE
 * in r->flags. Implemented in profile.c. */
int bc_cast_profile_fill(bc_cast_result *r, int points);

/* The ranges of a recipe's drive (ca, speed, flow_rate or film, whichever d->drive names)
 * and of the tube's radius, shared by bc_cast_run and the programs (src/program/). */
int cast_check_drive(const bc_cast_def *d);
int cast_check_radius(double radius);

#endif
