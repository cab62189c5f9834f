/* The blocks that a single pontoon's summary.json (run.c) and a bridge's (bridge_run.c) share,
 * written and read back with one piece of code each (src/run/summary_json.c): the head ("case",
 * "duration"), a channel's statistics and a deck's exceedance. Private. */
#ifndef FREEBOARD_SUMMARY_JSON_H
#define FREEBOARD_SUMMARY_JSON_H

#include <stddef.h>
#include <stdio.h>

#include <freeboard/case.h>
#include <freeboard/run.h>
#include <freeboard/status.h>

#include "yamltree.h"

/* `{\n  "case": NAME,\n  "duration": D` (the summary's opening, the case's recorded time [s]). */
void fb_summary_write_head(FILE* f, const fbCaseDef* def);

/* `"NAME": {"min": X, "max": X, "mean": X, "std": X}` (17 significant digits, null for none). */
void fb_summary_write_channel(FILE* f, const char* name, const fbChannelStats* channel);

/* `{"count": N, "duration": X, "H_max": X, "H_max_t": X, "Fz_min": X, "Fz_min_t": X}`, the
 * times null without an event. */
void fb_summary_write_exceedance(FILE* f, const fbDeckStats* deck);

/* A shallow-water deck's water balance, `"deck_flow": {"water", "inflow", "outflow",
 * "balance"}` with balance = inflow - outflow - water on deck at the end [kg]. */
void fb_summary_write_deck_flow(FILE* f, double water, double inflow, double outflow);

/* Parses a summary's text (`name` for messages) and refuses a key given twice. Returns the
 * parser's status with "name:line:column: sentence" in msg; free *root with fb_yaml_free. */
fbStatus fb_summary_parse(const char* text, size_t length, const char* name, fbYamlNode** root,
                          char* msg, size_t msg_size);

/* The head of a parsed summary: a mapping with "case" (into case_name) and "duration" [s].
 * FB_ERR_PARSE with *bad the key at fault. */
fbStatus fb_summary_read_head(const fbYamlNode* root, char* case_name, size_t size,
                              double* duration, const char** bad);

/* A channel's statistics, the mapping `key` of `channels` (may be NULL). FB_ERR_PARSE when
 * absent or mistyped. */
fbStatus fb_summary_read_channel(const fbYamlNode* channels, const char* key, double* min,
                                 double* max, double* mean, double* std);

/* An exceedance mapping (may be NULL) as fb_summary_write_exceedance writes it. FB_ERR_PARSE
 * when absent or mistyped. */
fbStatus fb_summary_read_exceedance(const fbYamlNode* ex, int* count, double* duration,
                                    double* H_max, double* H_max_t, double* Fz_min,
                                    double* Fz_min_t);

/* FB_ERR_PARSE's message: "name:line:column: not a freeboard KIND: 'BAD' is missing or
 * mistyped" (KIND "summary", "bridge summary"). Returns FB_ERR_PARSE. */
fbStatus fb_summary_fail(char* msg, size_t msg_size, const char* name, const fbYamlNode* root,
                         const char* kind, const char* bad);

#endif
