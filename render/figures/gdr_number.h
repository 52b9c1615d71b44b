/* gdr_number.h — a fast exact reader for the decimal numbers the project's
 * own files hold (%.17g and shorter, '.' as the decimal point): the same
 * value and the same end pointer as strtod in the C locale, bit for bit,
 * for every input. The common forms take a short path; everything else
 * (long digit strings, large exponents, hexadecimal, inf/nan, leading
 * blanks, a possible rounding tie) is handed to strtod itself.
 *
 * Not here: locales (the files are written in the C locale, gd_format.h),
 * errno beyond what strtod sets on the inputs it is handed.
 */
#ifndef GDR_NUMBER_H
#define GDR_NUMBER_H

/* As strtod(s, end) in the C locale; end may be NULL. */
double gdr_strtod(const char *s, char **end);

/* The same, and which path read it: 1 to 3 the short paths of
 * gdr_number.c, 0 strtod (for the tests' count of the short paths). */
double gdr_strtod_path(const char *s, char **end, int *path);

#endif
