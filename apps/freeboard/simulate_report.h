/* What freeboard simulate reports besides the files every run writes: the figures and the table,
 * for a pontoon or a bridge (simulate_report.c). */
#ifndef FREEBOARD_SIMULATE_REPORT_H
#define FREEBOARD_SIMULATE_REPORT_H

#include <stddef.h>

#include <freeboard/freeboard.h>

#include "runout.h"

/* A shallow-water deck's depth field at its pontoon's largest event. */
typedef struct DeckDepth {
    double* h;     /* the depth on each flow cell at the most negative Fz, or NULL (cell model) */
    double *x, *y; /* the flow cells' centres, copied when the run starts: a bridge run in one
                      thread holds only its baseline's model (no flow grid) at the end [m] */
    int count;     /* flow cells */
    double Fz;     /* that Fz [N] (0: none yet) */
    double t;      /* its time [s] */
    int fz_col;    /* the pontoon's Fz_deck channel in a row */
} DeckDepth;

/* What the run with deck loads keeps for the figures as it goes. */
typedef struct SimulateEvents {
    RowWindow wet;    /* the rows around the largest freeboard exceedance of any pontoon */
    RowWindow dry;    /* around the lowest deck clearance (a pontoon), the largest heave (a
                         bridge) */
    int pontoons;     /* entries of depth */
    DeckDepth* depth; /* per pontoon (a single pontoon: one), or NULL */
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
