/* geardyn/export.h — GD_API marks a function of the public API. The
 * library is compiled with hidden visibility by default, so only what is
 * declared with GD_API is exported from libgeardyn (`nm -D` lists nothing
 * else); for a program that includes the header it changes nothing.
 */
#ifndef GEARDYN_EXPORT_H
#define GEARDYN_EXPORT_H

#if defined(__GNUC__) || defined(__clang__)
#define GD_API __attribute__((visibility("default")))
#else
#define GD_API
#endif

#endif
