/* geardyn.c — the command-line program: subcommand dispatch, --help (the
 * global text, or one command's with examples), --version. What the subcommands share is in gd_cli_options.c and
 * gd_cli_cases.c.
 */
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gd_cli.h"
#include "geardyn/version.h"

static const char usage_text[] =
    "usage: geardyn COMMAND [OPTIONS]\n"
    "\n"
    "Dynamics of a helical gear pair: time-varying mesh stiffness, backlash,\n"
    "bending-torsion-axial vibration.\n"
    "\n"
    "commands:\n"
    "  run CASEFILE [--out DIR] [--case ID] [--stride N] [--window W]\n"
    "      [--max-steps N] [--no-response] [--jobs N]\n"
    "      solve every case of CASEFILE (or only ID) and write per case\n"
    "      DIR/<id>/params.json, response.csv, summary.json (the contract),\n"
    "      spectrum.csv and modes.json (DIR: out)\n"
    "  run CASEFILE --shard K/N|slurm [--out DIR] [--jobs N] ...\n"
    "      solve shard K (0-based) of N of the study: its cases, audits,\n"
    "      sensitivity and sweeps, with DIR/shard.json\n"
    "  merge DIR... --out DIR\n"
    "      join the folders of all N shards into one results folder\n"
    "  animate CASEFILE [--case ID] [--frames N] [--size WxH] [--view V]\n"
    "      [--out DIR] [--max-steps N]\n"
    "      render the tooth contact of one case (the first without --case) over\n"
    "      one mesh period from the start of its steady window:\n"
    "      DIR/<id>/animation/frame_*.png (3D), poa_*.png (plane of action),\n"
    "      contact.webp (animated) and frames.json\n"
    "  modes CASEFILE [--case ID]\n"
    "      print the natural frequencies and mode shapes of the linearised pair\n"
    "  report CASEFILE [--out DIR] [--stride N] [--window W] [--max-steps N]\n"
    "      [--jobs N] [--spectrum-scale S]\n"
    "      run every case, audit the numerics, run the [sensitivity] variations,\n"
    "      draw every figure and write DIR/index.html (DIR: out); DIR/case.ini,\n"
    "      provenance.json, audit.json, sensitivity.json, figures/ beside it\n"
    "  report --from DIR [--spectrum-scale S]\n"
    "      redraw the figures and rewrite the report of DIR without solving\n"
    "\n"
    "options:\n"
    "  --out DIR     output folder (default: out); also -o DIR\n"
    "  --case ID     only the case with this id\n"
    "  --stride N    store a row every N steps (overrides solver.output_stride)\n"
    "  --window W    spectrum window: rectangular (default), hann, flattop\n"
    "  --spectrum-scale S\n"
    "                report: the spectra figures' amplitude axis: linear\n"
    "                (default), db (re the largest peak, 80 dB) or log (4 decades)\n"
    "  --frames N    animate: number of frames (default 48)\n"
    "  --size WxH    animate: frame size in pixels (default 800x600)\n"
    "  --view V      animate: pair (default, both gears) or mesh (close view)\n"
    "  --max-steps N refuse a case of more than N integration steps (default\n"
    "                1e9, about 2 minutes of RK4; at most 1e11)\n"
    "  --no-response run: no response.csv (solver.write_response = false)\n"
    "  --shard K/N   run: only shard K (0..N-1) of N; slurm: K and N from\n"
    "                SLURM_ARRAY_TASK_ID, _MIN and _COUNT\n"
    "  --jobs N      run, report: solve N cases at once (default: the online\n"
    "                cores; at most 256); the files are the same bytes\n"
    "  --quiet       no per-case lines on stderr\n"
    "  --help        this text; COMMAND --help: that command's help\n"
    "  --version     geardyn's version\n"
    "\n"
    "Before anything is solved or written every case is checked: its steps\n"
    "against --max-steps, its memory against the machine's, and the output's\n"
    "size against the free space of DIR; an output over 1 GB is announced.\n"
    "\n"
    "exit status: 0 done; 1 a case failed to solve or write; 2 bad input or\n"
    "usage (nothing written)\n";

static void print_usage(FILE *to)
{
    fputs(usage_text, to);
}

/* Each command's own help: its usage line first, what it does, its
 * options, and examples (run from the source folder, on the example case
 * file). */
static const struct {
    const char *name, *text;
} command_help[] = {
    {"run",
     "usage: geardyn run CASEFILE [--out DIR] [--case ID] [--stride N] [--window W]\n"
     "                   [--max-steps N] [--no-response] [--jobs N] [--quiet]\n"
     "\n"
     "Solves every case of CASEFILE (or only ID) and writes per case\n"
     "DIR/<id>/params.json, response.csv, summary.json (the output contract),\n"
     "spectrum.csv and modes.json. DIR defaults to out.\n"
     "\n"
     "options:\n"
     "  --out DIR     output folder (default: out; -o DIR too)\n"
     "  --case ID     only the case with this id\n"
     "  --stride N    store a row every N steps (overrides solver.output_stride)\n"
     "  --window W    spectrum window: rectangular (default), hann, flattop\n"
     "  --max-steps N refuse a case of more than N integration steps (default 1e9)\n"
     "  --no-response no response.csv (solver.write_response = false)\n"
     "  --jobs N      solve N cases at once (default: the online cores)\n"
     "  --quiet       no per-case lines on stderr\n"
     "\n"
     "examples:\n"
     "  geardyn run examples/paper.ini\n"
     "  geardyn run examples/paper.ini --case helix-18 --out /tmp/h18\n"
     "  geardyn run examples/paper.ini --window hann --jobs 2 --no-response\n"
     "\n"
     "--shard K/N solves only shard K (0-based) of N of the study that\n"
     "geardyn report would solve (cases with derived.json, their audit, the\n"
     "sensitivity of each study's middle case, the sweeps, the Monte Carlo\n"
     "samples in blocks) into DIR with\n"
     "DIR/shard.json; --shard slurm takes K and N from a Slurm job array\n"
     "(SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN, SLURM_ARRAY_TASK_COUNT).\n"
     "geardyn merge joins the N folders. --case and --no-response do not\n"
     "apply to --shard. E.g. --shard 0/3 --out /tmp/s0.\n"},
    {"merge",
     "usage: geardyn merge DIR... --out DIR [--quiet]\n"
     "\n"
     "Joins the folders of every shard of one study (geardyn run --shard K/N)\n"
     "into one results folder, the same bytes as the study run in one process\n"
     "(provenance.json apart), for geardyn report --from. Refuses (exit 2,\n"
     "nothing written) shards of different case files or geardyn versions,\n"
     "of different N, two folders of one shard, a missing shard, and a\n"
     "folder without shard.json or without a folder its shard.json lists.\n"
     "\n"
     "options:\n"
     "  --out DIR     the merged results folder (required; -o DIR too)\n"
     "  --quiet       no closing line on stderr\n"
     "\n"
     "examples:\n"
     "  geardyn merge /tmp/s0 /tmp/s1 /tmp/s2 --out /tmp/all\n"
     "  geardyn merge shards/* --out results && geardyn report --from results\n"},
    {"report",
     "usage: geardyn report CASEFILE [--out DIR] [--stride N] [--window W] [--max-steps N]\n"
     "                      [--jobs N] [--quiet]\n"
     "       geardyn report --from DIR\n"
     "\n"
     "Runs every case, audits the numerics, runs the [sensitivity] variations,\n"
     "draws every figure and writes DIR/index.html (DIR: out), with DIR/case.ini,\n"
     "provenance.json, audit.json, sensitivity.json and figures/ beside it, and\n"
     "the tooth-contact animation in DIR/animation/. With --from it redraws the\n"
     "figures and rewrites the report of DIR without solving.\n"
     "\n"
     "options:\n"
     "  --out DIR     output folder (default: out; -o DIR too)\n"
     "  --from DIR    redraw the report of a results folder\n"
     "  --stride N    store a row every N steps (overrides solver.output_stride)\n"
     "  --window W    spectrum window: rectangular (default), hann, flattop\n"
     "  --max-steps N refuse a case of more than N integration steps (default 1e9)\n"
     "  --jobs N      solve N cases at once (default: the online cores)\n"
     "  --quiet       no progress lines on stderr\n"
     "\n"
     "examples:\n"
     "  geardyn report examples/paper.ini --out /tmp/paper\n"
     "  geardyn report --from /tmp/paper\n"
     "  geardyn report examples/paper.ini --out /tmp/paper --jobs 1 --window hann\n"},
    {"animate",
     "usage: geardyn animate CASEFILE [--case ID] [--frames N] [--size WxH] [--view V]\n"
     "                       [--out DIR] [--max-steps N] [--quiet]\n"
     "\n"
     "Solves one case (the first of the file without --case) and draws its tooth\n"
     "contact over one mesh period T_m from t_0, the first stored row at or after\n"
     "solver.t_steady_s: frame i at t_0 + i T_m / N, N frames (not the whole\n"
     "run, not the whole steady window). Writes DIR/<id>/animation/: frame_*.png\n"
     "(3D, both gears whole and named, the contact lines coloured by the load\n"
     "per unit length F_n/L on a scale from the least to the greatest load of\n"
     "these frames, dashed where teeth hide them), poa_*.png (the same instants\n"
     "in the plane of action), contact.webp (animated) and frames.json.\n"
     "\n"
     "options:\n"
     "  --case ID     the case to animate (default: the first)\n"
     "  --frames N    frames over the mesh period (default 48; at most 10000)\n"
     "  --size WxH    frame size in pixels (default 800x600; 480x360 to 4096x4096)\n"
     "  --view V      3D view: pair (default, both gears) or mesh (close on the\n"
     "                contact lines, the wheel cut along the plane of action)\n"
     "  --out DIR     output folder (default: out; -o DIR too)\n"
     "  --max-steps N refuse a case of more than N integration steps (default 1e9)\n"
     "  --quiet       no line on stderr when done\n"
     "\n"
     "examples:\n"
     "  geardyn animate examples/paper.ini --out /tmp/anim\n"
     "  geardyn animate examples/paper.ini --case torque-300 --frames 24 --size 640x480\n"
     "  geardyn animate examples/paper.ini --case helix-18 --view mesh\n"},
    {"modes",
     "usage: geardyn modes CASEFILE [--case ID]\n"
     "\n"
     "Prints the natural frequencies and mass-normalised mode shapes of the\n"
     "linearised pair (mean stiffness, backlash closed) of every case (or only\n"
     "ID), lowest first. Modes are numbered from 0, as in modes.json (\"index\")\n"
     "and the report's modes table.\n"
     "\n"
     "options:\n"
     "  --case ID     only the case with this id\n"
     "\n"
     "examples:\n"
     "  geardyn modes examples/paper.ini\n"
     "  geardyn modes examples/paper.ini --case helix-18\n"},
};

/* The help of command cmd, or false when it has none. */
static bool print_command_help(const char *cmd)
{
    for (size_t i = 0; i < sizeof command_help / sizeof command_help[0]; i++)
        if (strcmp(cmd, command_help[i].name) == 0) {
            fputs(command_help[i].text, stdout);
            return true;
        }
    return false;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        print_usage(stderr);
        return GD_EXIT_USAGE;
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 || strcmp(cmd, "help") == 0) {
        /* geardyn help COMMAND: that command's help */
        if (strcmp(cmd, "help") == 0 && argc >= 3) {
            if (print_command_help(argv[2]))
                return GD_EXIT_OK;
            fprintf(stderr, "geardyn: unknown command '%s' (see geardyn --help)\n", argv[2]);
            return GD_EXIT_USAGE;
        }
        print_usage(stdout);
        return GD_EXIT_OK;
    }
    if (strcmp(cmd, "--version") == 0) {
        printf("geardyn %s\n", GD_VERSION);
        return GD_EXIT_OK;
    }
    /* COMMAND ... --help (or -h) anywhere: that command's help, whatever
     * else is on the line. */
    for (int i = 2; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            if (print_command_help(cmd))
                return GD_EXIT_OK;
            fprintf(stderr, "geardyn: unknown command '%s' (see geardyn --help)\n", cmd);
            return GD_EXIT_USAGE;
        }
    }
    if (strcmp(cmd, "run") == 0)
        return gd_cli_run(argc, argv);
    if (strcmp(cmd, "animate") == 0)
        return gd_cli_animate(argc, argv);
    if (strcmp(cmd, "modes") == 0)
        return gd_cli_modes(argc, argv);
    if (strcmp(cmd, "merge") == 0)
        return gd_cli_merge(argc, argv);
    if (strcmp(cmd, "report") == 0) {
        return gd_cli_report(argc, argv);
    }
    fprintf(stderr, "geardyn: unknown command '%s' (see geardyn --help)\n", cmd);
    return GD_EXIT_USAGE;
}
