/* PIECE_OBSERVATIONS (msgs/piece_observations_t.lcm) decoded without
 * allocating, for the loop thread: lcm-gen's decoder mallocs its strings. */
#ifndef EXECUTIVE_OBS_DECODE_H
#define EXECUTIVE_OBS_DECODE_H

#include "verify.h"

/* 0, or -1 for a message that is not a well-formed piece_observations_t
 * (wrong fingerprint, truncated, count out of range). Names longer than one
 * letter are kept as piece 0 (they match no plan piece). */
int obs_decode(const void *data, int len, verify_observation_t *o);

#endif
