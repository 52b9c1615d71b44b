/* gd_cli_gl.c — loads the 3D renderer module (render/gears3d/
 * gdr_gl_module.h) the first time frames are drawn, so that no other
 * command maps OSMesa and its libLLVM (README "Speed" gives the cost).
 * gd_cli_module.c finds the file; a module whose table sizes differ from
 * this program's is refused.
 */
#include <dlfcn.h>
#include <string.h>

#include "gd_cli.h"
#include "gdr_gl_module.h"

static const gdr_gl_module *loaded;

const gdr_gl_module *gd_cli_gl(gd_error *err)
{
    if (loaded != NULL)
        return loaded;
    void *h = NULL;
    void *sym = gd_cli_module_entry("3D renderer", GDR_GL_MODULE_FILE, GD_GL_MODULE_INSTALL_REL,
                                    GD_GL_MODULE_BUILD, GDR_GL_MODULE_ENTRY, &h, err);
    if (sym == NULL)
        return NULL;
    gdr_gl_module_entry_fn entry;
    /* POSIX: a function pointer converts from dlsym's void * this way. */
    memcpy(&entry, &sym, sizeof entry);
    const gdr_gl_module *t = entry();
    if (t == NULL || t->size != sizeof *t || t->model_size != sizeof(gd_model)
        || t->options_size != sizeof(gdr_animate_options)
        || t->stats_size != sizeof(gdr_animate_stats) || t->error_size != sizeof(gd_error)) {
        dlclose(h);
        return gd_error_set(err, GD_ERR_IO, "3D renderer module %s is not this build's",
                            GDR_GL_MODULE_FILE),
               NULL;
    }
    loaded = t;
    return t;
}

void gd_cli_gl_release_caches(void)
{
    if (loaded != NULL)
        loaded->release_caches();
}
