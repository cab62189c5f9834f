/* The shared blocks of summary.json, written and read back (summary_json.h). */
#include "summary_json.h"

#include <math.h>

void fb_summary_write_head(FILE* f, const fbCaseDef* def) {
    fprintf(f, "{\n  \"case\": ");
    fb_json_string(f, def->name);
    fprintf(f, ",\n  \"duration\": ");
    fb_json_number(f, def->sim.duration);
}

void fb_summary_write_deck_flow(FILE* f, double water, double inflow, double outflow) {
    fprintf(f, "\"deck_flow\": {\"water\": ");
    fb_json_number(f, water);
    fprintf(f, ", \"inflow\": ");
    fb_json_number(f, inflow);
    fprintf(f, ", \"outflow\": ");
    fb_json_number(f, outflow);
    fprintf(f, ", \"balance\": ");
    fb_json_number(f, inflow - outflow - water);
    fprintf(f, "}");
}

void fb_summary_write_channel(FILE* f, const char* name, const fbChannelStats* c) {
    fprintf(f, "\"%s\": {\"min\": ", name);
    fb_json_number(f, c->min);
    fprintf(f, ", \"max\": ");
    fb_json_number(f, c->max);
    fprintf(f, ", \"mean\": ");
    fb_json_number(f, c->mean);
    fprintf(f, ", \"std\": ");
    fb_json_number(f, fb_channel_std(c));
    fprintf(f, "}");
}

void fb_summary_write_exceedance(FILE* f, const fbDeckStats* d) {
    fprintf(f, "{\"count\": %d, \"duration\": ", d->exceedance.count);
    fb_json_number(f, d->exceedance.duration);
    fprintf(f, ", \"H_max\": ");
    fb_json_number(f, d->H_max);
    fprintf(f, ", \"H_max_t\": ");
    fb_json_number(f, d->exceedance.count ? d->H_max_t : NAN);
    fprintf(f, ", \"Fz_min\": ");
    fb_json_number(f, d->Fz_min);
    fprintf(f, ", \"Fz_min_t\": ");
    fb_json_number(f, d->exceedance.count ? d->Fz_min_t : NAN);
    fprintf(f, "}");
}

fbStatus fb_summary_parse(const char* text, size_t length, const char* name, fbYamlNode** root,
                          char* msg, size_t msg_size) {
    *root = NULL;
    fbStatus st = fb_yaml_parse(text, length, name, root, msg, msg_size);
    if (st == FB_OK) {
        st = fb_yaml_unique_keys(*root, name, msg, msg_size); /* a key twice: refused */
    }
    if (st != FB_OK) {
        fb_yaml_free(*root);
        *root = NULL;
    }
    return st;
}

fbStatus fb_summary_read_head(const fbYamlNode* root, char* case_name, size_t size,
                              double* duration, const char** bad) {
    *bad = "case";
    if (!root || root->kind != FB_YAML_MAPPING) {
        return FB_ERR_PARSE;
    }
    const fbYamlNode* node = fb_yaml_find(root, "case", NULL);
    if (!node || !fb_yaml_string(node)) {
        return FB_ERR_PARSE;
    }
    snprintf(case_name, size, "%s", fb_yaml_string(node));
    *bad = "duration";
    return fb_yaml_number(root, "duration", duration);
}

fbStatus fb_summary_read_channel(const fbYamlNode* channels, const char* key, double* min,
                                 double* max, double* mean, double* std) {
    const fbYamlNode* ch = channels ? fb_yaml_find(channels, key, NULL) : NULL;
    if (!ch || fb_yaml_number(ch, "min", min) != FB_OK || fb_yaml_number(ch, "max", max) != FB_OK ||
        fb_yaml_number(ch, "mean", mean) != FB_OK || fb_yaml_number(ch, "std", std) != FB_OK) {
        return FB_ERR_PARSE;
    }
    return FB_OK;
}

fbStatus fb_summary_read_exceedance(const fbYamlNode* ex, int* count, double* duration,
                                    double* H_max, double* H_max_t, double* Fz_min,
                                    double* Fz_min_t) {
    double n;
    if (!ex || fb_yaml_number(ex, "count", &n) != FB_OK ||
        fb_yaml_number(ex, "duration", duration) != FB_OK ||
        fb_yaml_number(ex, "H_max", H_max) != FB_OK ||
        fb_yaml_number(ex, "H_max_t", H_max_t) != FB_OK ||
        fb_yaml_number(ex, "Fz_min", Fz_min) != FB_OK ||
        fb_yaml_number(ex, "Fz_min_t", Fz_min_t) != FB_OK) {
        return FB_ERR_PARSE;
    }
    *count = (int)n;
    return FB_OK;
}

fbStatus fb_summary_fail(char* msg, size_t msg_size, const char* name, const fbYamlNode* root,
                         const char* kind, const char* bad) {
    snprintf(msg, msg_size, "%s:%d:%d: not a freeboard %s: '%s' is missing or mistyped", name,
             root ? root->line : 1, root ? root->column : 1, kind, bad);
    return FB_ERR_PARSE;
}
