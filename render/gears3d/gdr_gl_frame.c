/* gdr_gl_frame.c — OSMesa context, GLSL shading, supersampled read-back
 * (interface and conventions in gdr_gl_frame.h).
 *
 * Why supersampling rather than a multisample framebuffer: the OSMesa
 * buffer is the client's memory, so rendering s x s larger into it and
 * averaging on the CPU is exact, deterministic (the same frame twice gives
 * the same bytes, which the tests assert) and needs no extra blit path.
 *
 * Lights move with the camera so that any view is lit the same way. Faces
 * are drawn two-sided (a normal facing away from the eye is flipped).
 *
 * Two programs from one fragment source: the plain one (uncut gears, the
 * seen parts of the contact lines) is compiled without the dash and
 * hatched-section branches, the full one (cut instances, the hidden
 * dashes) with them. llvmpipe runs the code of a branch on a uniform for
 * every fragment it shades; without them a 48-frame animation costs about
 * 12 % less rasterising CPU (48 overview frames at 4x multisampling, CPU
 * time of the process, interleaved runs), the same bytes.
 *
 * The multisample resolve (a blit: a shader fetching every sample of every
 * pixel) is limited to the rectangle the frame's meshes and tubes can
 * cover: the projection of each mesh's bounding cylinder about its z axis
 * and of the tubes' vertices, 2 pixels wider. Outside it every sample
 * holds the clear colour, whose mean is that colour, so clearing the
 * output buffer to the same colour there gives the same bytes
 * (test_anim_frame_cost compares with the whole resolve). On the overview
 * the rectangle is half the frame (597 x 399 of 800 x 600); the 3D frames
 * cost 2-3 % less CPU (144 frames of each kind alternating in one
 * process, the machine loaded: 10.55 against 10.88 s, 11.47 against
 * 11.71 s), the resolve having been 7-12 % of it.
 */
#define _XOPEN_SOURCE 700 /* M_PI */
#include "gdr_gl_frame.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <cglm/cglm.h>

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A linked program and its uniforms (-1: the compiler removed it). */
typedef struct {
    GLuint id;
    GLint u_mvp, u_model, u_nmat, u_color, u_vcolor, u_eye, u_l1, u_l2, u_alpha, u_emit;
    GLint u_clip, u_clip2, u_section, u_dash;
} program;

enum { PROG_PLAIN, PROG_FULL };

struct gdr_gl {
    OSMesaContext ctx;
    int width, height, ss, bw, bh;
    float background[3];
    uint8_t *buffer;                       /* bw x bh RGBA, top row first */
    program prog[2];                       /* PROG_PLAIN, PROG_FULL */
    GLuint vao;
    GLuint vbo_pos[GDR_GL_MAX_MESHES], vbo_nrm[GDR_GL_MAX_MESHES], ibo[GDR_GL_MAX_MESHES];
    GLsizei n_index[GDR_GL_MAX_MESHES];
    float mesh_cyl[GDR_GL_MAX_MESHES][3];  /* the mesh's bounding cylinder about its z axis:
                                            * radius, min z, max z (m) */
    bool resolve_whole;
    GLuint ov_pos, ov_nrm, ov_rgb;
    GLuint fbo, rb_color, rb_depth;        /* multisample target (0: supersampling) */
    int samples;
    int ss_section;                        /* hatch scale of cut sections: pixels of the render buffer */
    char renderer[256];
};

/* The vertex stage hands on what is linear over a triangle, so that the
 * fragment stage does less: the vector to the eye (u_eye - p interpolates
 * to u_eye minus the interpolated p) and the squared colour (gamma 2 in),
 * flat since every triangle has one colour (a mesh's uniform, a tube's
 * vertices alike): 6 interpolated varyings instead of 9. */
static const char *vs_src =
    "#version 330 core\n"
    "layout(location = 0) in vec3 a_pos;\n"
    "layout(location = 1) in vec3 a_nrm;\n"
    "layout(location = 2) in vec3 a_col;\n"
    "uniform mat4 u_mvp, u_model;\n"
    "uniform mat3 u_nmat;\n"
    "uniform vec3 u_color, u_eye;\n"
    "uniform int u_vcolor;\n"
    "uniform vec4 u_clip, u_clip2;\n"
    "out vec3 v_eye, v_nrm;\n"
    "flat out vec3 v_base;\n"
    "void main() {\n"
    "  vec3 p = (u_model * vec4(a_pos, 1.0)).xyz;\n"
    "  v_eye = u_eye - p;\n"
    "  v_nrm = u_nmat * a_nrm;\n"
    "  vec3 c = u_vcolor != 0 ? a_col : u_color;\n"
    "  v_base = c * c;\n"
    "  gl_ClipDistance[0] = dot(u_clip, vec4(p, 1.0));\n"
    "  gl_ClipDistance[1] = dot(u_clip2, vec4(p, 1.0));\n"
    "  gl_Position = u_mvp * vec4(a_pos, 1.0);\n"
    "}\n";

/* Blinn-Phong in linear light (gamma 2 in and out: squares and a square
 * root, cheaper than pow on llvmpipe; specular exponents 64 and 32 by
 * repeated squaring). Written for llvmpipe, which runs every operation
 * for every fragment: the half vectors are never formed, since with unit
 * l and v, n . normalize(l + v) = (n . l + n . v) / sqrt(2 + 2 l . v); the
 * two-sided flip negates three dot products instead of the normal; the
 * terms are never negative, so the gamma needs min(c, 1), not a clamp.
 * The frames are those of the textbook form within 1 of 255 in a channel
 * (48 overview frames, mean difference below 0.0001); the fragment stage
 * costs about a third less (README, Speed: the animation). */
static const char *fs_version = "#version 330 core\n";
static const char *fs_plain = "#define GDR_PLAIN 1\n";
static const char *fs_full = "";
static const char *fs_src =
    "in vec3 v_eye, v_nrm;\n"
    "flat in vec3 v_base;\n"
    "uniform vec3 u_l1, u_l2;\n"
    "uniform float u_alpha, u_emit;\n"
    "uniform int u_section, u_dash;\n"
    "out vec4 o_col;\n"
    "void main() {\n"
    "#ifndef GDR_PLAIN\n"
    "  if (u_dash != 0 && mod(floor(gl_FragCoord.x / float(u_dash)) + floor(gl_FragCoord.y / float(u_dash)), 2.0) > 0.5) discard;\n"
    "  if (u_section != 0 && !gl_FrontFacing) {\n"
    "    float h = mod(gl_FragCoord.x + gl_FragCoord.y, 11.0 * float(u_section));\n"
    "    o_col = vec4(h < 1.2 * float(u_section) ? vec3(0.62, 0.56, 0.50) : vec3(0.84, 0.80, 0.74), 1.0);\n"
    "    return;\n"
    "  }\n"
    "#endif\n"
    "  vec3 n = v_nrm * inversesqrt(dot(v_nrm, v_nrm));\n"
    "  vec3 v = v_eye * inversesqrt(dot(v_eye, v_eye));\n"
    "  float nv = dot(n, v), n1 = dot(n, u_l1), n2 = dot(n, u_l2);\n"
    "  if (nv < 0.0) { nv = -nv; n1 = -n1; n2 = -n2; }\n"
    "  float d1 = max(n1, 0.0), d2 = max(n2, 0.0);\n"
    "  float h1 = max((n1 + nv) * inversesqrt(2.0 + 2.0 * dot(u_l1, v)), 0.0);\n"
    "  float h2 = max((n2 + nv) * inversesqrt(2.0 + 2.0 * dot(u_l2, v)), 0.0);\n"
    "  h1 *= h1; h1 *= h1; h1 *= h1; h1 *= h1; h1 *= h1; h1 *= h1;\n"
    "  h2 *= h2; h2 *= h2; h2 *= h2; h2 *= h2; h2 *= h2;\n"
    "  float rim = 1.0 - nv;\n"
    "  rim = rim * rim * rim;\n"
    "  vec3 c = v_base * (0.10 + 0.80 * d1 + 0.30 * d2 + 0.10 * rim) + vec3(0.45 * h1 + 0.12 * h2);\n"
    "  c = mix(c, v_base, u_emit);\n"
    "  o_col = vec4(sqrt(min(c, 1.0)), u_alpha);\n"
    "}\n";

static gd_status compile(GLenum kind, const char *const *src, int n_src, GLuint *out, gd_error *err)
{
    GLuint s = glCreateShader(kind);
    glShaderSource(s, n_src, src, NULL);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[400] = "";
        glGetShaderInfoLog(s, (GLsizei)sizeof log, NULL, log);
        glDeleteShader(s);
        return gd_error_set(err, GD_ERR_NUMERIC, "GLSL %s shader: %s",
                            kind == GL_VERTEX_SHADER ? "vertex" : "fragment", log);
    }
    *out = s;
    return GD_OK;
}

static gd_status link_program(program *p, bool plain, gd_error *err)
{
    GLuint vs = 0, fs = 0;
    const char *fs_parts[3] = {fs_version, plain ? fs_plain : fs_full, fs_src};
    gd_status st = compile(GL_VERTEX_SHADER, &vs_src, 1, &vs, err);
    if (st != GD_OK) return st;
    if ((st = compile(GL_FRAGMENT_SHADER, fs_parts, 3, &fs, err)) != GD_OK) { glDeleteShader(vs); return st; }
    p->id = glCreateProgram();
    glAttachShader(p->id, vs);
    glAttachShader(p->id, fs);
    glLinkProgram(p->id);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(p->id, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[400] = "";
        glGetProgramInfoLog(p->id, (GLsizei)sizeof log, NULL, log);
        return gd_error_set(err, GD_ERR_NUMERIC, "GLSL link: %s", log);
    }
    p->u_mvp = glGetUniformLocation(p->id, "u_mvp");
    p->u_model = glGetUniformLocation(p->id, "u_model");
    p->u_nmat = glGetUniformLocation(p->id, "u_nmat");
    p->u_color = glGetUniformLocation(p->id, "u_color");
    p->u_vcolor = glGetUniformLocation(p->id, "u_vcolor");
    p->u_eye = glGetUniformLocation(p->id, "u_eye");
    p->u_l1 = glGetUniformLocation(p->id, "u_l1");
    p->u_l2 = glGetUniformLocation(p->id, "u_l2");
    p->u_alpha = glGetUniformLocation(p->id, "u_alpha");
    p->u_emit = glGetUniformLocation(p->id, "u_emit");
    p->u_clip = glGetUniformLocation(p->id, "u_clip");
    p->u_clip2 = glGetUniformLocation(p->id, "u_clip2");
    p->u_section = glGetUniformLocation(p->id, "u_section");
    p->u_dash = glGetUniformLocation(p->id, "u_dash");
    return GD_OK;
}

static gd_status make_current(gdr_gl *gl, gd_error *err)
{
    if (!OSMesaMakeCurrent(gl->ctx, gl->buffer, GL_UNSIGNED_BYTE, gl->bw, gl->bh))
        return gd_error_set(err, GD_ERR_NUMERIC, "OSMesaMakeCurrent failed for a %dx%d buffer",
                            gl->bw, gl->bh);
    OSMesaPixelStore(OSMESA_Y_UP, 0);   /* row 0 of the buffer is the top row */
    return GD_OK;
}

gd_status gdr_gl_alloc(const gdr_gl_config *cfg, gdr_gl **out, gd_error *err)
{
    *out = NULL;
    if (cfg->width < 16 || cfg->height < 16 || cfg->width > 4096 || cfg->height > 4096 ||
        cfg->supersample < 1 || cfg->supersample > 4)
        return gd_error_set(err, GD_ERR_INPUT,
                            "frame size %dx%d, supersampling %d: need 16..4096 pixels a side and 1..4",
                            cfg->width, cfg->height, cfg->supersample);
    gdr_gl *gl = calloc(1, sizeof *gl);
    if (!gl) return gd_error_set(err, GD_ERR_NOMEM, "OpenGL frame state");
    gl->width = cfg->width;
    gl->height = cfg->height;
    gl->ss = cfg->supersample;
    gl->resolve_whole = cfg->resolve_whole;
    /* The first MakeCurrent is at the output size (multisampling needs no
     * more); only the supersampling fallback makes it larger. */
    gl->bw = cfg->width;
    gl->bh = cfg->height;
    memcpy(gl->background, cfg->background, sizeof gl->background);
    gl->buffer = malloc((size_t)gl->bw * (size_t)gl->bh * 4 * (size_t)(gl->ss * gl->ss));
    gd_status st = GD_OK;
    if (!gl->buffer) { st = gd_error_set(err, GD_ERR_NOMEM, "a %dx%d render buffer", gl->bw, gl->bh); goto fail; }
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24,
                           OSMESA_STENCIL_BITS, 0, OSMESA_ACCUM_BITS, 0,
                           OSMESA_PROFILE, OSMESA_COMPAT_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    gl->ctx = OSMesaCreateContextAttribs(attribs, NULL);
    if (!gl->ctx) { st = gd_error_set(err, GD_ERR_NUMERIC, "OSMesaCreateContextAttribs: no OpenGL 3.3 compatibility context"); goto fail; }
    if ((st = make_current(gl, err)) != GD_OK) goto fail;
    const char *rend = (const char *)glGetString(GL_RENDERER), *ver = (const char *)glGetString(GL_VERSION);
    snprintf(gl->renderer, sizeof gl->renderer, "%s, OpenGL %s", rend ? rend : "?", ver ? ver : "?");

    for (int k = 0; k < 2; k++)
        if ((st = link_program(&gl->prog[k], k == PROG_PLAIN, err)) != GD_OK) goto fail;
    /* Multisampling: s^2 samples a pixel (capped by GL_MAX_SAMPLES) into a
     * multisample framebuffer resolved by a blit into the OSMesa buffer:
     * llvmpipe shades once a pixel and tests coverage per sample, so this
     * costs a fraction of supersampling. If the framebuffer cannot be made
     * complete, fall back to supersampling. */
    if (gl->ss > 1) {
        GLint max_samples = 0;
        glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
        int want = gl->ss * gl->ss;
        if (want > max_samples) want = max_samples;
        if (want >= 2) {
            glGenFramebuffers(1, &gl->fbo);
            glGenRenderbuffers(1, &gl->rb_color);
            glGenRenderbuffers(1, &gl->rb_depth);
            glBindRenderbuffer(GL_RENDERBUFFER, gl->rb_color);
            glRenderbufferStorageMultisample(GL_RENDERBUFFER, want, GL_RGBA8, gl->width, gl->height);
            glBindRenderbuffer(GL_RENDERBUFFER, gl->rb_depth);
            glRenderbufferStorageMultisample(GL_RENDERBUFFER, want, GL_DEPTH_COMPONENT24, gl->width, gl->height);
            glBindFramebuffer(GL_FRAMEBUFFER, gl->fbo);
            glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, gl->rb_color);
            glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, gl->rb_depth);
            if (glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE && glGetError() == GL_NO_ERROR) {
                gl->samples = want;   /* the OSMesa buffer only receives the resolved image */
            } else {
                glBindFramebuffer(GL_FRAMEBUFFER, 0);
                glDeleteFramebuffers(1, &gl->fbo);
                glDeleteRenderbuffers(1, &gl->rb_color);
                glDeleteRenderbuffers(1, &gl->rb_depth);
                gl->fbo = gl->rb_color = gl->rb_depth = 0;
            }
            glBindFramebuffer(GL_FRAMEBUFFER, 0);
        }
        if (!gl->samples) {   /* supersampling: the buffer s times larger */
            gl->bw = gl->width * gl->ss;
            gl->bh = gl->height * gl->ss;
            if ((st = make_current(gl, err)) != GD_OK) goto fail;
        }
    }
    gl->ss_section = gl->samples ? 1 : gl->ss;
    snprintf(gl->renderer + strlen(gl->renderer), sizeof gl->renderer - strlen(gl->renderer),
             gl->samples ? ", %dx multisampling" : ", %dx%d supersampling", gl->samples ? gl->samples : gl->ss, gl->ss);
    glGenVertexArrays(1, &gl->vao);
    glGenBuffers(1, &gl->ov_pos);
    glGenBuffers(1, &gl->ov_nrm);
    glGenBuffers(1, &gl->ov_rgb);
    *out = gl;
    return GD_OK;
fail:
    gdr_gl_free(gl);
    return st;
}

void gdr_gl_free(gdr_gl *gl)
{
    if (!gl) return;
    if (gl->ctx) {
        if (gl->buffer && make_current(gl, NULL) == GD_OK) {
            for (int i = 0; i < GDR_GL_MAX_MESHES; i++) {
                if (gl->vbo_pos[i]) glDeleteBuffers(1, &gl->vbo_pos[i]);
                if (gl->vbo_nrm[i]) glDeleteBuffers(1, &gl->vbo_nrm[i]);
                if (gl->ibo[i]) glDeleteBuffers(1, &gl->ibo[i]);
            }
            if (gl->ov_pos) glDeleteBuffers(1, &gl->ov_pos);
            if (gl->ov_nrm) glDeleteBuffers(1, &gl->ov_nrm);
            if (gl->ov_rgb) glDeleteBuffers(1, &gl->ov_rgb);
            if (gl->vao) glDeleteVertexArrays(1, &gl->vao);
            if (gl->fbo) glDeleteFramebuffers(1, &gl->fbo);
            if (gl->rb_color) glDeleteRenderbuffers(1, &gl->rb_color);
            if (gl->rb_depth) glDeleteRenderbuffers(1, &gl->rb_depth);
            for (int k = 0; k < 2; k++)
                if (gl->prog[k].id) glDeleteProgram(gl->prog[k].id);
        }
        OSMesaDestroyContext(gl->ctx);
    }
    free(gl->buffer);
    free(gl);
}

const char *gdr_gl_renderer(const gdr_gl *gl) { return gl->renderer; }

gd_status gdr_gl_set_mesh(gdr_gl *gl, int slot, const gdr_mesh *m, gd_error *err)
{
    if (slot < 0 || slot >= GDR_GL_MAX_MESHES)
        return gd_error_set(err, GD_ERR_INPUT, "mesh slot %d: need 0..%d", slot, GDR_GL_MAX_MESHES - 1);
    gd_status st = make_current(gl, err);
    if (st != GD_OK) return st;
    if (!gl->vbo_pos[slot]) {
        glGenBuffers(1, &gl->vbo_pos[slot]);
        glGenBuffers(1, &gl->vbo_nrm[slot]);
        glGenBuffers(1, &gl->ibo[slot]);
    }
    glBindBuffer(GL_ARRAY_BUFFER, gl->vbo_pos[slot]);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(3 * m->n_vertices * sizeof(float)), m->position, GL_STATIC_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, gl->vbo_nrm[slot]);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(3 * m->n_vertices * sizeof(float)), m->normal, GL_STATIC_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gl->ibo[slot]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, (GLsizeiptr)(3 * m->n_triangles * sizeof(uint32_t)), m->index, GL_STATIC_DRAW);
    gl->n_index[slot] = (GLsizei)(3 * m->n_triangles);
    float *cyl = gl->mesh_cyl[slot];
    double r2 = 0;
    cyl[1] = INFINITY;
    cyl[2] = -INFINITY;
    for (size_t v = 0; v < m->n_vertices; v++) {
        const float *p = m->position + 3 * v;
        r2 = fmax(r2, (double)p[0] * p[0] + (double)p[1] * p[1]);
        cyl[1] = fminf(cyl[1], p[2]);
        cyl[2] = fmaxf(cyl[2], p[2]);
    }
    cyl[0] = (float)(sqrt(r2) * (1 + 1e-6));
    if (glGetError() != GL_NO_ERROR)
        return gd_error_set(err, GD_ERR_NOMEM, "OpenGL could not hold a mesh of %zu triangles", m->n_triangles);
    return GD_OK;
}

gd_status gdr_gl_overlay_init(gdr_gl_overlay *o, size_t tubes, int sides, gd_error *err)
{
    memset(o, 0, sizeof *o);
    size_t cap = tubes * (size_t)sides * 6;
    o->position = malloc(3 * cap * sizeof(float));
    o->normal = malloc(3 * cap * sizeof(float));
    o->rgb = malloc(3 * cap * sizeof(float));
    if (!o->position || !o->normal || !o->rgb) {
        gdr_gl_overlay_fini(o);
        return gd_error_set(err, GD_ERR_NOMEM, "overlay of %zu tubes", tubes);
    }
    o->capacity = cap;
    o->show_hidden = 1;
    return GD_OK;
}

void gdr_gl_overlay_fini(gdr_gl_overlay *o)
{
    free(o->position);
    free(o->normal);
    free(o->rgb);
    memset(o, 0, sizeof *o);
}

void gdr_gl_overlay_add_tube(gdr_gl_overlay *o, const double p0[3], const double p1[3],
                             double radius_m, int sides, const float rgb[3])
{
    if (o->n_vertices + (size_t)sides * 6 > o->capacity) return;
    double a[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
    double la = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    if (!(la > 0)) return;
    for (int i = 0; i < 3; i++) a[i] /= la;
    /* Two unit vectors perpendicular to the axis. */
    double h[3] = {fabs(a[0]) < 0.9 ? 1.0 : 0.0, fabs(a[0]) < 0.9 ? 0.0 : 1.0, 0.0};
    double u[3] = {a[1] * h[2] - a[2] * h[1], a[2] * h[0] - a[0] * h[2], a[0] * h[1] - a[1] * h[0]};
    double lu = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    for (int i = 0; i < 3; i++) u[i] /= lu;
    double v[3] = {a[1] * u[2] - a[2] * u[1], a[2] * u[0] - a[0] * u[2], a[0] * u[1] - a[1] * u[0]};
    for (int k = 0; k < sides; k++) {
        double t0 = 2 * M_PI * k / sides, t1 = 2 * M_PI * (k + 1) / sides;
        double n0[3], n1[3];
        for (int i = 0; i < 3; i++) {
            n0[i] = cos(t0) * u[i] + sin(t0) * v[i];
            n1[i] = cos(t1) * u[i] + sin(t1) * v[i];
        }
        const double *ends[6] = {p0, p1, p1, p0, p1, p0};
        const double *nrm[6] = {n0, n0, n1, n0, n1, n1};
        for (int q = 0; q < 6; q++) {
            float *P = o->position + 3 * o->n_vertices, *N = o->normal + 3 * o->n_vertices;
            float *C = o->rgb + 3 * o->n_vertices;
            for (int i = 0; i < 3; i++) {
                P[i] = (float)(ends[q][i] + radius_m * nrm[q][i]);
                N[i] = (float)nrm[q][i];
                C[i] = rgb[i];
            }
            o->n_vertices++;
        }
    }
}

void gdr_gl_model_matrix(float m[16], double angle_rad, double tx_m, double ty_m, double tz_m)
{
    double c = cos(angle_rad), s = sin(angle_rad);
    memset(m, 0, 16 * sizeof(float));
    m[0] = (float)c; m[1] = (float)s;      /* column 0 */
    m[4] = (float)-s; m[5] = (float)c;     /* column 1 */
    m[10] = 1;
    m[12] = (float)tx_m; m[13] = (float)ty_m; m[14] = (float)tz_m; m[15] = 1;
}

#define RIM_SIDES 48

/* Grows the pixel rectangle r (x0, y0, x1, y1; OpenGL's window
 * coordinates, y up) by point p (model coordinates) seen through the
 * matrix mvp; false when p is not in front of the eye (w <= 0: its
 * projection is unbounded). */
static bool grow_rect(const gdr_gl *gl, const mat4 mvp, const float p[3], double r[4])
{
    vec4 in = {p[0], p[1], p[2], 1.0f}, c;
    glm_mat4_mulv((vec4 *)mvp, in, c);
    if (!(c[3] > 0)) return false;
    double x = 0.5 * ((double)c[0] / c[3] + 1) * gl->width, y = 0.5 * ((double)c[1] / c[3] + 1) * gl->height;
    r[0] = fmin(r[0], x); r[1] = fmin(r[1], y);
    r[2] = fmax(r[2], x); r[3] = fmax(r[3], y);
    return true;
}

static void set_attrib(GLuint index, GLuint vbo)
{
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glVertexAttribPointer(index, 3, GL_FLOAT, GL_FALSE, 0, NULL);
    glEnableVertexAttribArray(index);
}

gd_status gdr_gl_render(gdr_gl *gl, const gdr_camera *cam, const gdr_gl_instance *inst,
                        int n_inst, const gdr_gl_overlay *overlay, uint8_t *rgba,
                        gd_error *err)
{
    gd_status st = make_current(gl, err);
    if (st != GD_OK) return st;
    mat4 view, proj, vp;
    vec3 eye = {cam->eye[0], cam->eye[1], cam->eye[2]};
    vec3 tgt = {cam->target[0], cam->target[1], cam->target[2]};
    vec3 up = {cam->up[0], cam->up[1], cam->up[2]};
    glm_lookat(eye, tgt, up, view);
    glm_perspective(glm_rad(cam->fovy_deg), (float)gl->width / (float)gl->height,
                    cam->near_m, cam->far_m, proj);
    glm_mat4_mul(proj, view, vp);
    /* Camera basis for the lights: key light from upper left behind the
     * viewer, fill from the right. */
    vec3 fwd, right, cup;
    glm_vec3_sub(tgt, eye, fwd);
    glm_vec3_normalize(fwd);
    glm_vec3_cross(fwd, up, right);
    glm_vec3_normalize(right);
    glm_vec3_cross(right, fwd, cup);
    vec3 l1, l2;
    for (int i = 0; i < 3; i++) {
        l1[i] = -0.35f * right[i] + 0.45f * cup[i] - 0.82f * fwd[i];
        l2[i] = 0.65f * right[i] - 0.20f * cup[i] - 0.72f * fwd[i];
    }
    glm_vec3_normalize(l1);
    glm_vec3_normalize(l2);

    glBindFramebuffer(GL_FRAMEBUFFER, gl->fbo);
    glViewport(0, 0, gl->samples ? gl->width : gl->bw, gl->samples ? gl->height : gl->bh);
    glClearColor(gl->background[0], gl->background[1], gl->background[2], 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glEnable(GL_CULL_FACE);   /* closed solids, counter-clockwise outside */
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);
    glDisable(GL_BLEND);
    glBindVertexArray(gl->vao);
    for (int q = 0; q < 2; q++) {   /* the frame's uniforms, in both programs */
        const program *P = &gl->prog[q];
        const float none[4] = {0, 0, 0, 0};
        glUseProgram(P->id);
        glUniform3fv(P->u_eye, 1, eye);
        glUniform3fv(P->u_l1, 1, l1);
        glUniform3fv(P->u_l2, 1, l2);
        glUniform1f(P->u_alpha, 1.0f);
        glUniform1f(P->u_emit, 0.0f);
        glUniform1i(P->u_vcolor, 0);
        glUniform1i(P->u_dash, 0);
        glUniform1i(P->u_section, 0);
        glUniform4fv(P->u_clip, 1, none);
        glUniform4fv(P->u_clip2, 1, none);
    }
    glDisableVertexAttribArray(2);
    glVertexAttrib3f(2, 0, 0, 0);
    /* The rectangle to resolve (the top comment): grown by what is drawn. */
    double rect[4] = {INFINITY, INFINITY, -INFINITY, -INFINITY};
    bool whole = gl->resolve_whole;
    for (int k = 0; k < n_inst; k++) {
        int s = inst[k].slot;
        if (s < 0 || s >= GDR_GL_MAX_MESHES || !gl->vbo_pos[s]) continue;
        mat4 model, mvp;
        memcpy(model, inst[k].model, sizeof model);
        glm_mat4_mul(vp, model, mvp);
        /* The mesh's bounding cylinder: its rims as polygons of RIM_SIDES
         * about the circles (corners at R / cos(pi / RIM_SIDES)), whose
         * hull holds the cylinder and projects into their points' box. */
        const float *cyl = gl->mesh_cyl[s];
        double rc = cyl[0] / cos(M_PI / RIM_SIDES);
        for (int c = 0; c < 2 * RIM_SIDES && !whole; c++) {
            double a = 2 * M_PI * (c / 2) / RIM_SIDES;
            float p[3] = {(float)(rc * cos(a) * (1 + 1e-6)), (float)(rc * sin(a) * (1 + 1e-6)), cyl[1 + (c & 1)]};
            whole = !grow_rect(gl, mvp, p, rect);
        }
        mat3 nmat;
        glm_mat4_pick3(model, nmat);   /* rigid motion: the rotation is its own normal matrix */
        /* A cut-away instance: clipped by its plane, culling off so that
         * the inside shows through the cut, drawn as a hatched section
         * (the full program); an uncut one by the plain program. */
        int cut0 = inst[k].clip[0][0] != 0 || inst[k].clip[0][1] != 0 || inst[k].clip[0][2] != 0;
        int cut1 = inst[k].clip[1][0] != 0 || inst[k].clip[1][1] != 0 || inst[k].clip[1][2] != 0;
        int cut = cut0 || cut1;
        const program *P = &gl->prog[cut ? PROG_FULL : PROG_PLAIN];
        glUseProgram(P->id);
        glUniformMatrix4fv(P->u_mvp, 1, GL_FALSE, (const float *)mvp);
        glUniformMatrix4fv(P->u_model, 1, GL_FALSE, (const float *)model);
        glUniformMatrix3fv(P->u_nmat, 1, GL_FALSE, (const float *)nmat);
        glUniform3fv(P->u_color, 1, inst[k].rgb);
        if (cut0) glEnable(GL_CLIP_DISTANCE0);
        if (cut1) glEnable(GL_CLIP_DISTANCE1);
        if (cut) glDisable(GL_CULL_FACE);
        glUniform4fv(P->u_clip, 1, inst[k].clip[0]);
        glUniform4fv(P->u_clip2, 1, inst[k].clip[1]);
        glUniform1i(P->u_section, cut ? gl->ss_section : 0);
        set_attrib(0, gl->vbo_pos[s]);
        set_attrib(1, gl->vbo_nrm[s]);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gl->ibo[s]);
        glDrawElements(GL_TRIANGLES, gl->n_index[s], GL_UNSIGNED_INT, NULL);
        if (cut) { glDisable(GL_CLIP_DISTANCE0); glDisable(GL_CLIP_DISTANCE1); glEnable(GL_CULL_FACE); }
    }
    {   /* back to no cut in the full program (the hidden dashes use it) */
        const program *F = &gl->prog[PROG_FULL];
        const float none[4] = {0, 0, 0, 0};
        glUseProgram(F->id);
        glUniform1i(F->u_section, 0);
        glUniform4fv(F->u_clip, 1, none);
        glUniform4fv(F->u_clip2, 1, none);
    }
    if (overlay && overlay->n_vertices > 0) {
        mat4 id = GLM_MAT4_IDENTITY_INIT;
        mat3 id3 = GLM_MAT3_IDENTITY_INIT;
        for (size_t v = 0; v < overlay->n_vertices && !whole; v++)
            whole = !grow_rect(gl, vp, overlay->position + 3 * v, rect);
        for (int q = 0; q < 2; q++) {
            const program *P = &gl->prog[q];
            glUseProgram(P->id);
            glUniformMatrix4fv(P->u_mvp, 1, GL_FALSE, (const float *)vp);
            glUniformMatrix4fv(P->u_model, 1, GL_FALSE, (const float *)id);
            glUniformMatrix3fv(P->u_nmat, 1, GL_FALSE, (const float *)id3);
            glUniform1i(P->u_vcolor, 1);
            glUniform1f(P->u_emit, 0.35f);
        }
        glUseProgram(gl->prog[PROG_PLAIN].id);   /* the seen parts: no dashes */
        glDisable(GL_CULL_FACE);
        GLsizeiptr bytes = (GLsizeiptr)(3 * overlay->n_vertices * sizeof(float));
        glBindBuffer(GL_ARRAY_BUFFER, gl->ov_pos);
        glBufferData(GL_ARRAY_BUFFER, bytes, overlay->position, GL_STREAM_DRAW);
        glBindBuffer(GL_ARRAY_BUFFER, gl->ov_nrm);
        glBufferData(GL_ARRAY_BUFFER, bytes, overlay->normal, GL_STREAM_DRAW);
        glBindBuffer(GL_ARRAY_BUFFER, gl->ov_rgb);
        glBufferData(GL_ARRAY_BUFFER, bytes, overlay->rgb, GL_STREAM_DRAW);
        set_attrib(0, gl->ov_pos);
        set_attrib(1, gl->ov_nrm);
        set_attrib(2, gl->ov_rgb);
        /* Visible parts solid; parts behind a surface dashed through it (a
         * checker of opaque, nearly unshaded fragments, 4 output pixels a
         * square: a dash pattern along a line of any direction, which a
         * translucent ghost is not when it crosses dark shading). */
        glDrawArrays(GL_TRIANGLES, 0, (GLsizei)overlay->n_vertices);
        if (overlay->show_hidden) {
            glDepthMask(GL_FALSE);
            glDepthFunc(GL_GREATER);
            const program *F = &gl->prog[PROG_FULL];
            glUseProgram(F->id);
            glUniform1f(F->u_emit, 0.85f);
            glUniform1i(F->u_dash, 4 * gl->ss_section);
            /* The margin as a polygon offset towards the eye: window depth
             * w(z) = f (z - n) / (z (f - n)), dw/dz = n f / ((f - n) z^2) at
             * the target distance, in units of 2^-24 (the 24-bit buffer). */
            double zd = glm_vec3_distance(eye, tgt), nf = (double)cam->near_m * cam->far_m;
            double units = overlay->hidden_margin_m * nf / ((cam->far_m - cam->near_m) * zd * zd) * 16777216.0;
            if (units > 0) {
                glEnable(GL_POLYGON_OFFSET_FILL);
                glPolygonOffset(0.0f, (float)-units);
            }
            glDrawArrays(GL_TRIANGLES, 0, (GLsizei)overlay->n_vertices);
            glDisable(GL_POLYGON_OFFSET_FILL);
            glUniform1i(F->u_dash, 0);
            glDepthFunc(GL_LEQUAL);
            glDepthMask(GL_TRUE);
        }
        glDisableVertexAttribArray(2);
    }
    if (gl->samples) {   /* resolve into the OSMesa buffer */
        int x0 = 0, y0 = 0, x1 = gl->width, y1 = gl->height;
        if (!whole) {
            /* 2 pixels beyond the projected points: a sample a pixel away
             * from a vertex is never covered by its triangles, nor is one
             * the rounding of float coordinates moves by less than that */
            /* (clamped to the frame in double first: nothing drawn leaves
             * the rectangle at +-infinity, and no cast may overflow) */
            double W = gl->width, H = gl->height;
            x0 = (int)fmin(fmax(floor(rect[0]) - 2, 0), W);
            y0 = (int)fmin(fmax(floor(rect[1]) - 2, 0), H);
            x1 = (int)fmin(fmax(ceil(rect[2]) + 2, 0), W);
            y1 = (int)fmin(fmax(ceil(rect[3]) + 2, 0), H);
            glBindFramebuffer(GL_FRAMEBUFFER, 0);
            glClear(GL_COLOR_BUFFER_BIT);   /* the clear colour set above */
        }
        if (x1 > x0 && y1 > y0) {
            glBindFramebuffer(GL_READ_FRAMEBUFFER, gl->fbo);
            glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
            glBlitFramebuffer(x0, y0, x1, y1, x0, y0, x1, y1, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        }
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
    }
    glFinish();
    GLenum e = glGetError();
    if (e != GL_NO_ERROR)
        return gd_error_set(err, GD_ERR_NUMERIC, "OpenGL error 0x%04x while rendering a %dx%d frame",
                            (unsigned)e, gl->width, gl->height);
    /* Box filter s x s -> 1 (integer arithmetic: deterministic); with
     * multisampling the buffer is already the frame (s = 1). */
    int ss = gl->samples ? 1 : gl->ss, n = ss * ss;
    if (ss == 1) {   /* the frame as it is, opaque: a copy (the same bytes as the filter) */
        size_t npx = (size_t)gl->width * (size_t)gl->height;
        memcpy(rgba, gl->buffer, npx * 4);
        for (size_t i = 0; i < npx; i++) rgba[4 * i + 3] = 255;
        return GD_OK;
    }
    for (int y = 0; y < gl->height; y++) {
        uint8_t *dst = rgba + (size_t)y * (size_t)gl->width * 4;
        for (int x = 0; x < gl->width; x++) {
            unsigned acc[3] = {0, 0, 0};
            for (int dy = 0; dy < ss; dy++) {
                const uint8_t *src = gl->buffer + ((size_t)(y * ss + dy) * (size_t)gl->bw + (size_t)(x * ss)) * 4;
                for (int dx = 0; dx < ss; dx++)
                    for (int c = 0; c < 3; c++) acc[c] += src[4 * dx + c];
            }
            for (int c = 0; c < 3; c++) dst[4 * x + c] = (uint8_t)((acc[c] + (unsigned)n / 2) / (unsigned)n);
            dst[4 * x + 3] = 255;
        }
    }
    return GD_OK;
}
