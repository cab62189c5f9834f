/* What freeboard simulate reports besides the files every run writes: the figures and the table,
 * for a pontoon or a bridge (simulate_report.c). */
#ifndef FREEBOARD_SIMULATE_REPORT_H
#define FREEBOARD_SIMULATE_REPORT_H

#include <stddef.h>

#include <freeboard/freeboard.h>

#include "runout.h"

/* What the run with deck loads keeps for the figures as it goes. */
typedef struct SimulateEvents {
    RowWindow wet;   /* the rows around the largest freeboard exceedance of any pontoon */
    RowWindow dry;   /* around the lowest deck clearance (a pontoon), the largest heave (a
                        bridge) */
    double* depth;   /* the shallow-water depth field at the most negative Fz, or NULL */
    double depth_Fz; /* that Fz [N] */
    double depth_t;  /* its time [s] */
} SimulateEvents;

/* Draws the figures into the set being written (window.csv beside them). Sets *drawn (the
 * window figure) and *along (a bridge's bars). Returns 0, or -1 with a write error in msg. */
int simulate_figures(const ResultSet* rs, const fbRunner* runner, const fbRunnerStats* with,
                     const fbRunnerStats* without, const SimulateEvents* events,
                     const fbSeriesLayout* layout, int* drawn, int* along, char* msg,
                     size_t msg_size);

/* Prints the table a person reads, the models' notes and what was written where. */
void simulate_print(const fbRunner* runner, const fbRunnerStats* with, const fbRunnerStats* without,
                    const SimulateEvents* events, const char* dir, int formats, int drawn,
                    int along);

#endif
