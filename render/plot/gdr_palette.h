/* gdr_palette.h — the colour-blind-safe palette of Okabe & Ito (2008,
 * "Color Universal Design"), in the order the plots use for series: the
 * first colours are told apart under all three common colour-vision
 * deficiencies and in greyscale by lightness; yellow, weak on white, last.
 */
#ifndef GDR_PALETTE_H
#define GDR_PALETTE_H

typedef struct {
    double r, g, b; /* 0..1, sRGB */
} gdr_rgb;

typedef enum {
    GDR_OI_BLUE = 0,      /* #0072B2 */
    GDR_OI_VERMILLION,    /* #D55E00 */
    GDR_OI_GREEN,         /* #009E73 bluish green */
    GDR_OI_ORANGE,        /* #E69F00 */
    GDR_OI_PURPLE,        /* #CC79A7 reddish purple */
    GDR_OI_SKY,           /* #56B4E9 sky blue */
    GDR_OI_BLACK,         /* #000000 */
    GDR_OI_YELLOW,        /* #F0E442 */
    GDR_PALETTE_N
} gdr_palette_index;

/* Colour i of the series cycle (i >= 0; wraps after GDR_PALETTE_N). */
gdr_rgb gdr_palette_color(int i);

/* "#RRGGBB" of colour i, into buf (8 bytes or more); returns buf. */
const char *gdr_palette_hex(int i, char *buf);

#endif
