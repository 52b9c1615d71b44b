/* geardyn/geardyn.h — the whole public API of libgeardyn in one include:
 * read a case file, resolve its model, solve it, analyse the response, or
 * run a whole case file into a results folder (gd_study_run).
 *
 *     #include <geardyn/geardyn.h>
 *     cc prog.c $(pkg-config --cflags --libs geardyn)
 *
 * Every function is declared GD_API in the header of its module (listed
 * below, bottom layer first); the library exports nothing else. The
 * headers include only each other and standard C headers. What is not
 * here (the JSON writer, figures, the report, the command line) is internal and may change without notice.
 * examples/embed.c is a complete program.
 */
#ifndef GEARDYN_GEARDYN_H
#define GEARDYN_GEARDYN_H

#include "geardyn/export.h"
#include "geardyn/version.h"
#include "geardyn/status.h"

#include "geardyn/geometry.h"
#include "geardyn/stiffness.h"
#include "geardyn/transmission_error.h"

#include "geardyn/case.h"
#include "geardyn/casefile.h"

#include "geardyn/model.h"
#include "geardyn/modes.h"

#include "geardyn/response.h"
#include "geardyn/solve.h"

#include "geardyn/summary.h"
#include "geardyn/spectrum.h"

#include "geardyn/study.h"
#include "geardyn/montecarlo.h"

#endif
