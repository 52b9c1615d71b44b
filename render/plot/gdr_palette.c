/* gdr_palette.c — the Okabe–Ito colours as 8-bit sRGB (Okabe & Ito 2008,
 * the values of their Fig. 16), in the series order of gdr_palette.h. */
#include "gdr_palette.h"

#include <assert.h>
#include <stdio.h>

static const unsigned char okabe_ito[GDR_PALETTE_N][3] = {
    {0, 114, 178},   /* blue */
    {213, 94, 0},    /* vermillion */
    {0, 158, 115},   /* bluish green */
    {230, 159, 0},   /* orange */
    {204, 121, 167}, /* reddish purple */
    {86, 180, 233},  /* sky blue */
    {0, 0, 0},       /* black */
    {240, 228, 66},  /* yellow */
};

gdr_rgb gdr_palette_color(int i)
{
    assert(i >= 0);
    const unsigned char *c = okabe_ito[i % GDR_PALETTE_N];
    gdr_rgb out = {c[0] / 255.0, c[1] / 255.0, c[2] / 255.0};
    return out;
}

const char *gdr_palette_hex(int i, char *buf)
{
    assert(i >= 0 && buf != NULL);
    const unsigned char *c = okabe_ito[i % GDR_PALETTE_N];
    snprintf(buf, 8, "#%02X%02X%02X", c[0], c[1], c[2]);
    return buf;
}
