/* gd_format.h — writing a double as the output contract's %.17g, fast.
 *
 * glibc's snprintf("%.17g") costs 250-400 ns a number, several times what
 * the solver spends making it; gd_format_double17 writes the same bytes in
 * a few tens of ns, gd_format_doubles17_room about 14 ns a number of a row
 * with AVX2 in this host's faster state, 22-25 in its slower one
 * (gd_bench --format; gd_format.c for the method and its error bound).
 * The text is always the one snprintf(buf, n, "%.17g", x) writes in the C
 * locale under the default rounding mode (round to nearest): the decimal
 * point is always '.', whatever the locale.
 */
#ifndef GD_FORMAT_H
#define GD_FORMAT_H

#include <stddef.h>

/* Longest text gd_format_double17 writes, without the NUL:
 * "-1.2345678901234567e-308" is 24 characters. */
#define GD_FORMAT_DOUBLE17_MAX 24

/* Room gd_format_double17_room needs: it may write up to 36 bytes. */
#define GD_FORMAT_DOUBLE17_ROOM 48

/* Writes finite x as %.17g into buf, NUL-terminated; returns the length.
 * buf must have room for GD_FORMAT_DOUBLE17_MAX + 1 bytes, and all of them
 * may be written (bytes after the NUL are unspecified): a caller appending
 * to a line reserves that much, not the text's length. x must be finite (an
 * assertion: callers refuse NaN and Inf first). Thread-safe; the first call
 * builds a table once (about 1 ms). */
size_t gd_format_double17(double x, char *buf);

/* The same text, for writers that append to a buffer with room to spare
 * (response.csv's): buf must have GD_FORMAT_DOUBLE17_ROOM bytes of room,
 * any of which may be written (bytes after the NUL are unspecified). The
 * text is made in place, without gd_format_double17's copy out of a local
 * array (gd_format.c says why that copy is slow). */
size_t gd_format_double17_room(double x, char *buf);

/* x[0], ..., x[n - 1] (n >= 1, all finite) as %.17g separated by commas,
 * NUL-terminated, into buf with GD_FORMAT_DOUBLES17_ROOM(n) bytes of room,
 * any of which may be written; returns the length. One call a row of
 * response.csv: the fast path is inlined in the loop. */
#define GD_FORMAT_DOUBLES17_ROOM(n) ((size_t)(n) * (GD_FORMAT_DOUBLE17_MAX + 1) + GD_FORMAT_DOUBLE17_ROOM)
size_t gd_format_doubles17_room(const double *x, size_t n, char *buf);

/* The shortest of %.15g, %.16g and %.17g of finite x that reads back
 * (strtod) as x's bits, '.' for the point: the JSON files' numbers
 * (gd_json.h). buf as gd_format_double17's. Most numbers take no snprintf
 * or strtod: %.17g's digits are exact (as above), and whether a 15- or
 * 16-digit rounding of them reads back is one multiplication or division
 * (Clinger's fast path), past its range one strtod of the candidate's
 * text; gd_format.c says why that is exact and when snprintf and strtod
 * still decide. Thread-safe. */
size_t gd_format_double_shortest(double x, char *buf);

/* Its fast path alone: the same text, or 0 where snprintf and strtod would
 * decide. For test_format_shortest, which counts how often. */
size_t gd_format_double_shortest_fast(double x, char *buf);

/* The fast path alone: as gd_format_double17, but returns 0 and leaves buf
 * unspecified where the 128-bit product cannot decide the rounding (ties,
 * and values within the error bound of a rounding boundary); those are the
 * cases gd_format_double17 hands to snprintf. For tests and the benchmark,
 * which count how often that happens. */
size_t gd_format_double17_fast(double x, char *buf);

/* The fallback alone: snprintf's %.17g with the locale's point made '.',
 * into buf of GD_FORMAT_DOUBLE17_MAX + 1 bytes; for test_format, since no
 * double is known to take it (gd_format.c). */
size_t gd_format_double17_fallback(double x, char *buf);

/* The digits pass of gd_format_doubles17_room: BASE is SSE2 (baseline
 * x86-64; portable C elsewhere), AVX2 makes the digits of four numbers in
 * one 256-bit pass (gd_format.c). The first use picks AVX2 where the CPU
 * and the OS support it. The texts are the same bytes on either. */
typedef enum {
    GD_FORMAT_PATH_AUTO,
    GD_FORMAT_PATH_BASE,
    GD_FORMAT_PATH_AVX2,
} gd_format_path;

/* Makes every later gd_format_doubles17_room call (all threads) take
 * path; AUTO is the first use's choice. Returns the path now in use: not
 * AVX2 where it is not supported. For test_format and the benchmark, which
 * compare the two; not to be called while another thread formats. */
gd_format_path gd_format_set_path(gd_format_path path);

/* The path gd_format_doubles17_room takes now. */
gd_format_path gd_format_path_in_use(void);

#endif
