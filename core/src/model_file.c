/* walkbench — the walker as URDF and as SDF (model_file.h).
 *
 * Pure text from the description: the bodies, joints and inertias of
 * docs/model.md §8, the ground, and what the format cannot say (gravity,
 * the initial state, the step, the law) in a comment at the top with the
 * numbers.  Every number is written with %.17g, which reads back exactly.
 * docs/export.md describes both structures; the comment beside each block
 * names the description keys behind its numbers.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "walkbench/model_file.h"

#define N "%.17g"

/* The ground: a box 1000 m x 1 m x 1000 m whose top face is Y = 0, the
 * same as engines/dart's in-code ground. */
#define GROUND_DEPTH 1.0
#define GROUND_SIZE 1000.0

/* 90 degrees about the leg's X axis (opts->tilted_inertia) */
#define QUARTER_TURN 1.5707963267948966

void wb_leg_merged(const wb_leg *L, double hip_mass, double *m, double *c, double *I)
{
    if (hip_mass == 0) { /* the leg's own numbers, exactly */
        *m = L->m;
        *c = L->c;
        *I = L->J;
        return;
    }
    *m = L->m + hip_mass;
    *c = L->m * L->c / *m;
    /* about the combined centre of mass: J + m_leg c_leg^2 about the hip,
     * less m c^2 (the hip mass at the hip adds nothing about the hip) */
    *I = L->J + L->m * L->c * L->c - *m * *c * *c;
}

void wb_model_sdf_dummy_mass(const wb_desc *d, double out[2])
{
    const double hip = d->M > 0 ? 0.0 : WB_MODEL_DUMMY_MASS;
    out[0] = WB_MODEL_DUMMY_MASS + hip; /* slider_x moves along X, the hip along both */
    out[1] = hip;
}

/* -x, never "-0" */
static double neg(double x)
{
    return x == 0 ? 0.0 : -x;
}

static const char *leg_section(int i)
{
    return i == 0 ? "[model]" : "[leg2]";
}

/* The foot shapes either format can say: the sphere and the box (neither
 * URDF nor SDF 1.6, the newest DART 6.12's SdfParser reads, has a
 * capsule). */
static int foot_supported(const wb_desc *d, const char *format, wb_error *err)
{
    if (d->foot.shape == WB_FOOT_CAPSULE)
        return wb_fail(err, WB_ERR_INPUT,
                       "%s: [foot] shape = capsule cannot be written as %s (the format has no capsule; "
                       "sphere or box can)",
                       d->name[0] ? d->name : "the walker", format);
    for (int i = 0; i < 2; ++i)
        if (d->foot.shape == WB_FOOT_SPHERE && !(d->leg[i].r > 0))
            return wb_fail(err, WB_ERR_INPUT, "%s: %s r = 0 (a point foot) cannot be written as a %s sphere",
                           d->name[0] ? d->name : "the walker", leg_section(i), format);
    return WB_OK;
}

/* The foot centre below the hip [m], along the leg: geometry.h's
 * placement (wb_foot_centre_local, which measures it from the centre of
 * mass), its lowest point at l from the hip -- l - r for the sphere, as
 * engines/dart's in-code foot, l - height/2 for the box. */
static double foot_below_hip(const wb_desc *d, int i)
{
    return d->leg[i].l - (d->foot.shape == WB_FOOT_BOX ? 0.5 * d->foot.height : d->leg[i].r);
}

/* The header comment: what the format cannot say, with the numbers. */
static void header(wb_text *t, const wb_desc *d, const wb_model_contact *c, const char *format, int urdf)
{
    const wb_initial *in = &d->init;
    wb_text_add(t, "<?xml version=\"1.0\"?>\n<!--\n");
    wb_text_add(t, "  The walker of %s as %s, written by walkbench%s%s (core/src/model_file.c).\n",
                d->name[0] ? d->name : "the built-in defaults (Table I)", format, c && c->mode ? " for " : "",
                c && c->mode ? c->mode : "");
    wb_text_add(t, "  Units SI (m, kg, kg m^2, s, rad); the frame is the ramp's: X down the ramp along\n"
                   "  its surface, Y out of it, Z out of the walking plane; the ground is Y = 0.\n\n");
    if (urdf)
        wb_text_add(t, "  URDF has no gravity, time step, initial state or compliant contact; set them:\n");
    else
        wb_text_add(t, "  SDF has no initial state of a joint that DART or Gazebo reads; set it:\n");
    if (urdf)
        wb_text_add(t, "  - gravity ([model] g, gamma): the ramp as tilted gravity (g sin gamma, -g cos gamma, 0)\n"
                       "    = (" N ", " N ", 0) m/s^2\n",
                    d->g * sin(d->gamma), -d->g * cos(d->gamma));
    wb_text_add(t, "  - initial state ([initial]): the paper's q = (x0, y0, theta1, theta2) =\n"
                   "    (" N ", " N ", " N ", " N ") and its rate (vx0, vy0, omega1, omega2) =\n"
                   "    (" N ", " N ", " N ", " N "),\n",
                in->x0, in->y0, in->theta1, in->theta2, in->vx0, in->vy0, in->omega1, in->omega2);
    if (urdf)
        wb_text_add(t, "    as joint leg1_planar's (x, y, rotation) = (x0, y0, theta1) and joint hip's\n"
                       "    angle theta2 - theta1 = " N " (rate omega2 - omega1 = " N ")\n",
                    in->theta2 - in->theta1, in->omega2 - in->omega1);
    else
        wb_text_add(t, "    as the joints' positions: hip_x = x0, hip_y = y0, leg1_hinge = theta1,\n"
                       "    leg2_hinge = theta2 (absolute"
                       " angles: exactly the paper's q), every link being written at q = 0\n");
    if (c && c->dt > 0)
        wb_text_add(t, "  - time step: " N " s (the mode's)%s\n", c->dt, urdf ? "" : ", the physics' max_step_size below");
    else if (urdf)
        wb_text_add(t, "  - time step: the mode's own (adaptive)\n");
    if (c && c->note) wb_text_add(t, "  - contact: %s\n", c->note);
    if (!urdf)
        wb_text_add(t, "\n  Links SDF needs that the walker has not: slider_x (the carriage of the hip's X)%s,\n"
                       "  each of mass " N " kg and principal moments " N " kg m^2 (SDF has no massless\n"
                       "  link; its default inertial is 1 kg): a relative " N " of the walker's mass.\n",
                    d->M > 0 ? "" : " and hip", WB_MODEL_DUMMY_MASS, WB_MODEL_DUMMY_MASS,
                    (d->M > 0 ? 1 : 2) * WB_MODEL_DUMMY_MASS / wb_desc_total_mass(d));
    wb_text_add(t, "-->\n");
}

/* A leg's inertial numbers: mass, centre of mass below the hip, the
 * moment about Z at that centre (leg 1 with the hip mass when merge). */
typedef struct leg_inertial {
    double m, c, I;
} leg_inertial;

static leg_inertial inertial_of(const wb_desc *d, int i, int merge)
{
    leg_inertial li;
    wb_leg_merged(&d->leg[i], merge && i == 0 ? d->M : 0.0, &li.m, &li.c, &li.I);
    return li;
}

/* The moments written: (I, I, I) in the body's axes, or tilted: (1.5 I,
 * I, 1.5 I) in axes turned 90 degrees about X (the body's Z is then the
 * principal Y: Izz = I for a loader that applies the rotation, 1.5 I for
 * one that drops it). */
static void moments(const wb_model_opts *o, double I, double out[3])
{
    const double side = o->tilted_inertia ? 1.5 * I : I;
    out[0] = side;
    out[1] = I;
    out[2] = side;
}

static void inertial_comment(wb_text *t, const wb_desc *d, const wb_model_opts *o, int i, int merge)
{
    const char *s = leg_section(i);
    wb_text_add(t, "    <!-- leg %d: mass %s m, centre of mass %s c below the hip (the body frame's origin),\n"
                   "         moment %s J about it about Z%s%s -->\n",
                i + 1, s, s, s, merge && i == 0 && d->M > 0 ? "; the hip point mass [model] M merged in "
                                                              "exactly (mass m + M, centre and moment by "
                                                              "parallel axes)"
                                                            : "",
                o->tilted_inertia ? "; written in principal axes turned 90 degrees about X, moments "
                                    "(1.5 J, J, 1.5 J): Izz = J once the rotation is applied"
                                  : "; the other two moments equal (nothing turns about them)");
}

static void foot_comment(wb_text *t, const wb_desc *d, int i)
{
    const char *s = leg_section(i);
    if (d->foot.shape == WB_FOOT_BOX)
        wb_text_add(t, "    <!-- foot %d: a box [foot] length x height x width, its centre %s l - height/2 below "
                       "the hip -->\n",
                    i + 1, s);
    else
        wb_text_add(t, "    <!-- foot %d: a sphere of radius %s r, its centre %s l - r below the hip -->\n", i + 1,
                    s, s);
}

/* URDF: <geometry> of foot i */
static void urdf_foot_geometry(wb_text *t, const wb_desc *d, int i)
{
    if (d->foot.shape == WB_FOOT_BOX)
        wb_text_add(t, "<geometry><box size=\"" N " " N " " N "\"/></geometry>", d->foot.length, d->foot.height,
                    d->foot.width);
    else
        wb_text_add(t, "<geometry><sphere radius=\"" N "\"/></geometry>", d->leg[i].r);
}

static void sdf_foot_geometry(wb_text *t, const wb_desc *d, int i)
{
    if (d->foot.shape == WB_FOOT_BOX)
        wb_text_add(t, "<geometry><box><size>" N " " N " " N "</size></box></geometry>", d->foot.length,
                    d->foot.height, d->foot.width);
    else
        wb_text_add(t, "<geometry><sphere><radius>" N "</radius></sphere></geometry>", d->leg[i].r);
}

static int take(wb_text *t, char **text, wb_error *err)
{
    *text = wb_text_take(t);
    if (!*text) return wb_fail(err, WB_ERR_NOMEM, "out of memory writing the model file");
    return WB_OK;
}

int wb_model_urdf(const wb_desc *d, const wb_model_opts *o, const wb_model_contact *c, char **text, wb_error *err)
{
    *text = NULL;
    if (o->format != WB_FORMAT_URDF) return wb_fail(err, WB_ERR_INPUT, "wb_model_urdf: the format is not URDF");
    int rc = foot_supported(d, "URDF", err);
    if (rc != WB_OK) return rc;
    wb_text t = {0};
    header(&t, d, c, "URDF", 1);
    wb_text_add(&t, "<robot name=\"walker\">\n");
    wb_text_add(&t, "  <link name=\"world\"/>\n\n");
    wb_text_add(&t, "  <!-- the ramp: a fixed box whose top face is Y = 0 (the ramp's slope is gravity's tilt) -->\n"
                    "  <link name=\"ground\">\n"
                    "    <collision name=\"ground\"><origin xyz=\"0 " N " 0\"/>"
                    "<geometry><box size=\"" N " " N " " N "\"/></geometry></collision>\n"
                    "  </link>\n"
                    "  <joint name=\"ground_weld\" type=\"fixed\"><parent link=\"world\"/><child link=\"ground\"/>"
                    "</joint>\n\n",
                -GROUND_DEPTH / 2, GROUND_SIZE, GROUND_DEPTH, GROUND_SIZE);
    for (int i = 0; i < 2; ++i) {
        const leg_inertial li = inertial_of(d, i, 1);
        double I[3];
        moments(o, li.I, I);
        wb_text_add(&t, "  <link name=\"leg%d\">\n", i + 1);
        inertial_comment(&t, d, o, i, 1);
        wb_text_add(&t, "    <inertial><origin xyz=\"0 " N " 0\"", neg(li.c));
        if (o->tilted_inertia) wb_text_add(&t, " rpy=\"" N " 0 0\"", QUARTER_TURN);
        wb_text_add(&t, "/><mass value=\"" N "\"/>\n"
                        "      <inertia ixx=\"" N "\" ixy=\"0\" ixz=\"0\" iyy=\"" N "\" iyz=\"0\" izz=\"" N "\"/>"
                        "</inertial>\n",
                    li.m, I[0], I[1], I[2]);
        foot_comment(&t, d, i);
        wb_text_add(&t, "    <collision name=\"foot%d\"><origin xyz=\"0 " N " 0\"/>", i + 1, -foot_below_hip(d, i));
        urdf_foot_geometry(&t, d, i);
        wb_text_add(&t, "</collision>\n  </link>\n");
        if (i == 0)
            wb_text_add(&t, "  <!-- leg 1 moves in the XY plane: (x, y, rotation) = (x0, y0, theta1), the hip "
                            "and leg 1's angle -->\n"
                            "  <joint name=\"leg1_planar\" type=\"planar\"><parent link=\"ground\"/>"
                            "<child link=\"leg1\"/>\n"
                            "    <origin xyz=\"0 0 0\"/><axis xyz=\"0 0 1\"/></joint>\n\n");
        else
            wb_text_add(&t, "  <!-- the hip: leg 2 about Z at leg 1's origin, angle theta2 - theta1 -->\n"
                            "  <joint name=\"hip\" type=\"continuous\"><parent link=\"leg1\"/><child link=\"leg2\"/>\n"
                            "    <origin xyz=\"0 0 0\"/><axis xyz=\"0 0 1\"/></joint>\n");
    }
    if (c && c->urdf_gazebo) {
        wb_text_add(&t, "\n  <!-- Gazebo's URDF extension: each foot's contact (its leg's collisions) -->");
        for (int i = 0; i < 2; ++i)
            wb_text_add(&t, "\n  <gazebo reference=\"leg%d\">\n%s\n  </gazebo>\n", i + 1, c->urdf_gazebo);
    }
    if (c && c->urdf_gazebo_ground)
        wb_text_add(&t, "\n  <gazebo reference=\"ground\">\n%s\n  </gazebo>\n", c->urdf_gazebo_ground);
    wb_text_add(&t, "</robot>\n");
    return take(&t, text, err);
}

/* SDF: an <inertial> with mass m, its centre `below` under the link
 * origin, principal moments I[3] (turned about X when tilted). */
static void sdf_inertial(wb_text *t, double m, double below, const double I[3], int tilted)
{
    wb_text_add(t, "      <inertial><pose>0 " N " 0 " N " 0 0</pose><mass>" N "</mass>\n"
                   "        <inertia><ixx>" N "</ixx><ixy>0</ixy><ixz>0</ixz><iyy>" N "</iyy><iyz>0</iyz>"
                   "<izz>" N "</izz></inertia></inertial>\n",
                neg(below), tilted ? QUARTER_TURN : 0.0, m, I[0], I[1], I[2]);
}

static void sdf_surface(wb_text *t, const wb_desc *d, const wb_model_contact *c, int ground)
{
    const char *given = !c ? NULL : ground && c->sdf_ground_surface ? c->sdf_ground_surface : c->sdf_surface;
    if (given) {
        wb_text_add(t, "        %s\n", given);
        return;
    }
    wb_text_add(t, "        <!-- friction: [contact] mud, the law's kinetic coefficient (SDF's Coulomb\n"
                   "             friction has one coefficient, not the law's curve through vs, mus, vd) -->\n"
                   "        <surface><friction><ode><mu>" N "</mu><mu2>" N "</mu2></ode></friction></surface>\n",
                d->contact.mud, d->contact.mud);
}

static void sdf_joint(wb_text *t, const char *name, const char *type, const char *parent, const char *child,
                      const char *axis)
{
    wb_text_add(t, "    <joint name=\"%s\" type=\"%s\"><parent>%s</parent><child>%s</child>"
                   "<axis><xyz>%s</xyz></axis></joint>\n",
                name, type, parent, child, axis);
}

int wb_model_sdf(const wb_desc *d, const wb_model_opts *o, const wb_model_contact *c, char **text, wb_error *err)
{
    *text = NULL;
    if (o->format != WB_FORMAT_SDF) return wb_fail(err, WB_ERR_INPUT, "wb_model_sdf: the format is not SDF");
    int rc = foot_supported(d, "SDF", err);
    if (rc != WB_OK) return rc;
    wb_text t = {0};
    header(&t, d, c, "SDF", 0);
    const double tiny[3] = {WB_MODEL_DUMMY_MASS, WB_MODEL_DUMMY_MASS, WB_MODEL_DUMMY_MASS};
    wb_text_add(&t, "<sdf version=\"1.6\">\n  <world name=\"walkbench\">\n");
    wb_text_add(&t, "    <!-- [model] g, gamma: the ramp as tilted gravity (g sin gamma, -g cos gamma, 0) -->\n"
                    "    <gravity>" N " " N " 0</gravity>\n",
                d->g * sin(d->gamma), -d->g * cos(d->gamma));
    wb_text_add(&t, "    <physics name=\"walkbench\" type=\"%s\">", c && c->sdf_physics ? c->sdf_physics : "ode");
    if (c && c->dt > 0)
        wb_text_add(&t, "<!-- the mode's fixed step --><max_step_size>" N "</max_step_size>", c->dt);
    wb_text_add(&t, "</physics>\n\n");
    wb_text_add(&t, "    <!-- the walker at q = 0: every link's frame at the hip, every joint's axis in it -->\n"
                    "    <model name=\"walker\">\n");
    wb_text_add(&t, "    <!-- the carriage of the hip's X (negligible mass, see the top) -->\n"
                    "    <link name=\"slider_x\">\n");
    sdf_inertial(&t, WB_MODEL_DUMMY_MASS, 0.0, tiny, 0);
    wb_text_add(&t, "    </link>\n");
    if (d->M > 0)
        wb_text_add(&t, "    <!-- the hip: [model] M, a point mass (moments negligible: it does not turn) -->\n");
    else
        wb_text_add(&t, "    <!-- the hip ([model] M = 0: negligible mass, see the top) -->\n");
    wb_text_add(&t, "    <link name=\"hip\">\n");
    sdf_inertial(&t, d->M > 0 ? d->M : WB_MODEL_DUMMY_MASS, 0.0, tiny, 0);
    wb_text_add(&t, "    </link>\n");
    for (int i = 0; i < 2; ++i) {
        const leg_inertial li = inertial_of(d, i, 0);
        double I[3];
        moments(o, li.I, I);
        wb_text_add(&t, "    <link name=\"leg%d\">\n", i + 1);
        inertial_comment(&t, d, o, i, 0);
        sdf_inertial(&t, li.m, li.c, I, o->tilted_inertia);
        foot_comment(&t, d, i);
        wb_text_add(&t, "      <collision name=\"foot%d\"><pose>0 " N " 0 0 0 0</pose>", i + 1, -foot_below_hip(d, i));
        sdf_foot_geometry(&t, d, i);
        wb_text_add(&t, "\n");
        sdf_surface(&t, d, c, 0);
        wb_text_add(&t, "      </collision>\n    </link>\n");
    }
    wb_text_add(&t, "    <!-- q = (x0, y0, theta1, theta2): two sliders carry the hip, each leg turns about Z "
                    "at it by its absolute angle -->\n");
    sdf_joint(&t, "hip_x", "prismatic", "world", "slider_x", "1 0 0");
    sdf_joint(&t, "hip_y", "prismatic", "slider_x", "hip", "0 1 0");
    sdf_joint(&t, "leg1_hinge", "revolute", "hip", "leg1", "0 0 1");
    sdf_joint(&t, "leg2_hinge", "revolute", "hip", "leg2", "0 0 1");
    wb_text_add(&t, "    </model>\n\n");
    wb_text_add(&t, "    <!-- the ramp: a static box whose top face is Y = 0 -->\n"
                    "    <model name=\"ground\"><static>true</static>\n"
                    "      <link name=\"ground\"><collision name=\"ground\"><pose>0 " N " 0 0 0 0</pose>"
                    "<geometry><box><size>" N " " N " " N "</size></box></geometry>\n",
                -GROUND_DEPTH / 2, GROUND_SIZE, GROUND_DEPTH, GROUND_SIZE);
    sdf_surface(&t, d, c, 1);
    wb_text_add(&t, "      </collision></link>\n    </model>\n");
    wb_text_add(&t, "  </world>\n</sdf>\n");
    return take(&t, text, err);
}
