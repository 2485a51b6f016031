/* walkbench export — the walker of a scenario as a model file (MJCF, URDF,
 * SDF) that other software's own loader reads, with a mode's contact. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_common.h"
#include "commands.h"
#include "engines.h"
#include "export.h"
#include "walkbench/report.h"

/* The mode a format is written for when --engine is not given: the stock
 * simulator that loads it, with its contact as the bench measures it. */
static const char *const DEFAULT_MODE[WB_NFORMATS] = {"mujoco-native-fixed", "dart-forced", "dart-rigid"};

static int run(const cli_command *c, cli_args *a)
{
    if (a->npositional != 1) {
        fprintf(stderr, "walkbench export: expected exactly one SCENARIO (see 'walkbench export --help')\n");
        return EXIT_INPUT;
    }
    if (!a->format) {
        fprintf(stderr, "walkbench export: --format mjcf|urdf|sdf is required\n");
        return EXIT_INPUT;
    }
    const int f = wb_model_format_find(a->format);
    if (f < 0) {
        fprintf(stderr, "walkbench export: --format %s: expected mjcf, urdf or sdf\n", a->format);
        return EXIT_INPUT;
    }
    const char *name = a->engine ? a->engine : DEFAULT_MODE[f];
    const wb_engine_ops *e = wb_engine_find(name);
    if (!e) {
        fprintf(stderr, "walkbench export: %s %s: not an engine of this build; 'walkbench engines' lists them\n",
                a->engine ? "--engine" : "the default mode for --format", name);
        return EXIT_INPUT;
    }
    wb_desc d;
    int rc = cli_load(c, a, a->positional[0], &d);
    if (!rc) rc = cli_apply_dt(c, a, e, &d);
    if (rc) return rc;
    const wb_model_opts o = {.format = (wb_model_format)f};
    char *text = NULL;
    wb_error err = {{0}};
    rc = wb_export_text(&d, e, &o, &text, &err);
    if (rc == WB_ERR_UNSUPPORTED) {
        char modes[1024];
        wb_export_modes((wb_model_format)f, modes, sizeof modes);
        fprintf(stderr, "walkbench export: %s; the modes that write %s: %s\n", err.msg, a->format, modes);
        return EXIT_INPUT;
    }
    if (rc != WB_OK) {
        fprintf(stderr, "walkbench export: %s\n", err.msg);
        return cli_exit(rc);
    }
    if (a->out) {
        rc = wb_write_text(a->out, text, &err);
        if (rc == WB_OK) fprintf(stderr, "walkbench export: wrote %s (%s, %s)\n", a->out, a->format, e->name);
        else fprintf(stderr, "walkbench export: %s\n", err.msg);
    } else if (fputs(text, stdout) == EOF || fflush(stdout) != 0) {
        rc = WB_ERR_IO; /* the dispatcher reports stdout's failure */
    }
    free(text);
    return rc == WB_OK ? 0 : EXIT_FAIL;
}

const cli_command cli_cmd_export = {
    .name = "export",
    .synopsis = "SCENARIO --format mjcf|urdf|sdf",
    .about =
        "Writes the walker of SCENARIO -- bodies, masses, inertias, the planar mechanism, the feet, the\n"
        "ground and the initial state -- as a model file that other software's own loader reads, with the\n"
        "contact of the mode --engine names in the format's own terms (default: mujoco-native-fixed for\n"
        "mjcf, dart-forced for urdf, dart-rigid for sdf), its settings from the scenario, --settings\n"
        "(e.g. scenarios/calibrated/mujoco-native-fixed.json) and --param.  Every block of the file has a\n"
        "comment naming the keys behind its numbers; numbers have 17 digits (they read back exactly).\n"
        "The modes built from these files by each library's loader (mujoco-mjcf-*, mujoco-urdf-*,\n"
        "dart-urdf-*, dart-sdf-*) are in 'walkbench engines' and the bench; docs/export.md has the details.\n"
        "\n"
        "What no file says, in any format: the stance/swing rule (a foot carries load only in stance;\n"
        "the swing foot passes the ground at mid-swing) -- install it in code beside the file, from the\n"
        "installed core (examples/mujoco_walk.c, examples/dart_walk.cpp); and the paper's Hertz law\n"
        "itself, which only a forced mode's hook applies.  Each format's limits:\n"
        "  mjcf  MuJoCo 2.2's MJCF: the ramp as tilted gravity, the hip on two slide joints so that qpos is\n"
        "        the paper's q, a hip of 1e-9 kg when model.M = 0 (MuJoCo refuses a massless moving body;\n"
        "        it adds 1e-9 kg to the x0 and y0 diagonal of the mass matrix), the initial state as\n"
        "        keyframe 0, the mode's timestep, integrator and cone; native-fixed's spring and damper as\n"
        "        a direct solref (-kp A, -kd A) with A MuJoCo's normalisation of the contact row.\n"
        "        mujoco-native (solref re-derived before every collision) cannot be written.\n"
        "  urdf  no gravity, time step, initial state or compliant contact in the format: the file's\n"
        "        comment gives them to set in code; a planar joint for leg 1 and a revolute joint for leg 2\n"
        "        (DART's DartLoader and MuJoCo's URDF compiler both read planar joints).\n"
        "        MuJoCo compiles it too: its contact, which URDF cannot say, is in the header to set in\n"
        "        code; ode-native-fixed adds Gazebo's <gazebo> tags (kp, kd, mu1, mu2).\n"
        "  sdf   no planar joint: two prismatic joints through links of negligible stated mass (1e-9 kg\n"
        "        each); the contact as <surface>: friction, and ODE's kp/kd/max_vel/min_depth\n"
        "        (ode-native-fixed) or Bullet's kp/kd (bullet-*-native-fixed) for Gazebo classic -- DART's\n"
        "        SDF parser drops the whole <surface> and an inertial pose's rotation (measured).\n",
    .options = O_ENGINE | O_SET | O_PARAM | O_SETTINGS | O_DT | O_FORMAT | O_OUTFILE,
    .run = run,
};
