/*
 * world_parse_robot.c: the world format's robot statements: robot, and the
 * per-robot sensor, laser and pose lines (docs/world-format.md).
 */
#include <math.h>
#include <string.h>

#include "host/simulator/world_parse_i.h"
#include "hal/hal_robot.h"

int wp_robot(wp_ctx *c, char **tok, int n)
{
    static const char *usage = "robot NAME MODEL X Y DEG goal GX GY";
    double v[5];
    if (n != 9) {
        return wp_count_err(c, "robot", n - 1, "8", usage);
    }
    if (!wp_name_ok(tok[1])) {
        return wp_err(c, "robot name '%s' is not valid; expected 1..31 of A-Z a-z 0-9 _ - .",
                    tok[1]);
    }
    int dup = world_find_robot(c->w, tok[1]);
    if (dup >= 0) {
        return wp_err(c, "duplicate robot name '%s' (first on line %d); expected unique names",
                    tok[1], c->w->robot[dup].line);
    }
    hal_robot_desc d;
    if (hal_robot_by_model(tok[2], &d) != HAL_OK) {
        return wp_err(c, "unknown robot model '%s'; expected pioneer2dx or labmate", tok[2]);
    }
    if (strcmp(tok[6], "goal") != 0) {
        return wp_err(c, "'%s' where 'goal' belongs; expected '%s'", tok[6], usage);
    }
    char *vt[5] = {tok[3], tok[4], tok[5], tok[7], tok[8]};
    if (wp_nums(c, vt, 5, v, usage) != 0) {
        return -1;
    }
    if (c->w->n_robots >= WORLD_MAX_ROBOTS) {
        return wp_err(c, "more than %d robots; expected fewer", WORLD_MAX_ROBOTS);
    }
    int i = world_add_robot(c->w, tok[1], tok[2], v[0], v[1], v[2], v[3], v[4]);
    if (i < 0) {
        return wp_err(c, "cannot add robot '%s' (out of memory); expected a smaller world", tok[1]);
    }
    c->w->robot[i].line = c->line;
    return 0;
}

static world_robot *robot_ref(wp_ctx *c, const char *kw, const char *name)
{
    int i = world_find_robot(c->w, name);
    if (i < 0) {
        wp_err(c, "%s: unknown robot '%s'; expected the name of a robot defined on an earlier line",
             kw, name);
        return NULL;
    }
    return &c->w->robot[i];
}

/* ---- sensor ROBOT TARGET KEY VALUE [KEY VALUE ...] ---- */

enum { K_SONAR = 1 << HAL_SONAR, K_IR = 1 << HAL_IR, K_LASER = 1 << HAL_LASER,
       K_BUMPER = 1 << HAL_BUMPER, K_RANGED = K_SONAR | K_IR | K_LASER, K_ALL = 15 };

typedef struct {
    const char *key;
    unsigned kinds;
    double lo, hi;  /* allowed values, inclusive (lo_open: lo excluded) */
    int lo_open;
    int integer;
    const char *what;
} skey;

static const skey keys[] = {
    {"noise", K_RANGED, 0, 10, 0, 0, "noise >= 0 (metres, 1 sigma)"},
    {"spurious", K_RANGED, 0, 1, 0, 0, "spurious in 0..1 (probability per reading)"},
    {"specular", K_SONAR, 0, 90, 0, 0, "specular in 0..90 (degrees of incidence)"},
    {"rays", K_SONAR | K_IR, 1, SIM_MAX_RAYS, 0, 1, "rays an integer in 1..16"},
    {"exact", K_SONAR, 0, 1, 0, 1, "exact 0 (rays) or 1 (the exact beam)"},
    {"beam", K_ALL, 0, 360, 1, 0, "beam in (0, 360] degrees"},
    {"min", K_RANGED, 0, 1000, 0, 0, "min in 0..1000 metres"},
    {"max", K_RANGED, 0, 1000, 1, 0, "max in (0, 1000] metres"},
    {"beams", K_LASER, 1, HAL_MAX_SCAN, 0, 1, "beams an integer in 1..722"},
    {"enabled", K_ALL, 0, 1, 0, 1, "enabled 0 or 1"},
};

static void keys_for(unsigned kind_bit, char *buf, size_t len)
{
    buf[0] = '\0';
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        if (keys[i].kinds & kind_bit) {
            size_t l = strlen(buf);
            snprintf(buf + l, len - l, "%s%s", l ? ", " : "", keys[i].key);
        }
    }
}

static void apply(world_robot *r, int i, const skey *k, double v)
{
    hal_sensor_desc *d = &r->desc.sensor[i];
    sim_sensor_params *p = &r->sensor[i];
    const char *key = k->key;
    if (strcmp(key, "noise") == 0) {
        if (d->kind == HAL_SONAR) p->sonar.noise = v;
        if (d->kind == HAL_IR) p->ir.noise = v;
        if (d->kind == HAL_LASER) p->laser.noise = v;
    } else if (strcmp(key, "spurious") == 0) {
        if (d->kind == HAL_SONAR) p->sonar.spurious = v;
        if (d->kind == HAL_IR) p->ir.spurious = v;
        if (d->kind == HAL_LASER) p->laser.spurious = v;
    } else if (strcmp(key, "specular") == 0) {
        p->sonar.specular_deg = v;
    } else if (strcmp(key, "rays") == 0) {
        if (d->kind == HAL_SONAR) p->sonar.rays = (int)v;
        if (d->kind == HAL_IR) p->ir.rays = (int)v;
    } else if (strcmp(key, "exact") == 0) {
        p->sonar.exact = (int)v;
    } else if (strcmp(key, "beam") == 0) {
        d->beam = v * M_PI / 180.0;
    } else if (strcmp(key, "min") == 0) {
        d->range_min = v;
    } else if (strcmp(key, "max") == 0) {
        d->range_max = v;
    } else if (strcmp(key, "beams") == 0) {
        d->n_beams = (uint16_t)v;
    } else if (strcmp(key, "enabled") == 0) {
        p->enabled = (int)v;
    }
}

static int parse_kind(const char *s, hal_sensor_kind *k)
{
    for (int i = 0; i < HAL_N_KINDS; i++) {
        if (strcmp(s, hal_sensor_kind_name((hal_sensor_kind)i)) == 0) {
            *k = (hal_sensor_kind)i;
            return 0;
        }
    }
    return -1;
}

int wp_sensor(wp_ctx *c, char **tok, int n)
{
    static const char *usage = "sensor ROBOT sonar|ir|laser|bumper|all|INDEX KEY VALUE ...";
    if (n < 5 || (n - 3) % 2 != 0) {
        return wp_err(c, "sensor takes a robot, a target and KEY VALUE pairs, got %d values; "
                       "expected '%s'",
                    n - 1, usage);
    }
    world_robot *r = robot_ref(c, "sensor", tok[1]);
    if (!r) {
        return -1;
    }
    /* the target: a kind, all, or an index into the description */
    unsigned kinds = 0;
    int index = -1;
    hal_sensor_kind kind;
    double iv;
    if (strcmp(tok[2], "all") == 0) {
        kinds = K_ALL;
    } else if (parse_kind(tok[2], &kind) == 0) {
        kinds = 1u << kind;
    } else if (wp_num(tok[2], &iv) == 0 && iv == floor(iv) && iv >= 0 && iv < r->desc.n_sensors) {
        index = (int)iv;
        kinds = 1u << r->desc.sensor[index].kind;
    } else {
        return wp_err(c, "sensor target '%s' is not valid; expected sonar, ir, laser, bumper, all "
                       "or an index 0..%d into robot %s's sensors",
                    tok[2], r->desc.n_sensors - 1, r->name);
    }
    int matched = 0;
    for (int i = 0; i < r->desc.n_sensors; i++) {
        matched += (index < 0 || i == index) && ((1u << r->desc.sensor[i].kind) & kinds);
    }
    if (!matched) {
        return wp_err(c, "robot %s has no %s sensors; expected a target it has", r->name, tok[2]);
    }
    for (int t = 3; t + 1 < n; t += 2) {
        const skey *k = NULL;
        for (size_t j = 0; j < sizeof keys / sizeof keys[0]; j++) {
            if (strcmp(tok[t], keys[j].key) == 0) {
                k = &keys[j];
            }
        }
        if (!k || (kinds != K_ALL && !(k->kinds & kinds))) {
            char list[160];
            keys_for(kinds, list, sizeof list);
            return wp_err(c, "sensor key '%s' does not apply to %s; expected one of %s", tok[t],
                        tok[2], list);
        }
        double v;
        if (wp_num(tok[t + 1], &v) != 0) {
            return wp_err(c, "'%s' is not a number; expected %s", tok[t + 1], k->what);
        }
        if (v < k->lo || v > k->hi || (k->lo_open && v == k->lo) ||
            (k->integer && v != floor(v))) {
            return wp_err(c, "sensor %s %g is out of range; expected %s", k->key, v, k->what);
        }
        int applied = 0;
        for (int i = 0; i < r->desc.n_sensors; i++) {
            unsigned bit = 1u << r->desc.sensor[i].kind;
            if ((index < 0 || i == index) && (bit & kinds) && (bit & k->kinds)) {
                apply(r, i, k, v);
                applied++;
            }
        }
        if (!applied) {
            return wp_err(c, "sensor key '%s' applies to none of robot %s's sensors; expected a key "
                           "of a kind it has",
                        k->key, r->name);
        }
    }
    int beams = 0;
    for (int i = 0; i < r->desc.n_sensors; i++) {
        const hal_sensor_desc *d = &r->desc.sensor[i];
        if (d->kind != HAL_BUMPER && !(d->range_min < d->range_max)) {
            return wp_err(c, "robot %s sensor %d: min %g is not below max %g; expected min < max",
                        r->name, i, d->range_min, d->range_max);
        }
        beams += d->kind == HAL_LASER ? d->n_beams : 0;
    }
    if (beams > HAL_MAX_SCAN) {
        return wp_err(c, "robot %s has %d laser beams; expected at most %d in all", r->name, beams,
                    HAL_MAX_SCAN);
    }
    return 0;
}

int wp_laser(wp_ctx *c, char **tok, int n)
{
    static const char *usage = "laser ROBOT X Y DEG FOV BEAMS MAX";
    double v[6];
    if (n != 8) {
        return wp_count_err(c, "laser", n - 1, "7", usage);
    }
    world_robot *r = robot_ref(c, "laser", tok[1]);
    if (!r || wp_nums(c, tok + 2, 6, v, usage) != 0) {
        return -1;
    }
    if (!(v[3] > 0.0 && v[3] <= 360.0)) {
        return wp_err(c, "laser field of view %g is not in (0, 360]; expected FOV in degrees", v[3]);
    }
    int beams = 0;
    for (int i = 0; i < r->desc.n_sensors; i++) {
        beams += r->desc.sensor[i].kind == HAL_LASER ? r->desc.sensor[i].n_beams : 0;
    }
    if (v[4] != floor(v[4]) || v[4] < 1 || beams + v[4] > HAL_MAX_SCAN) {
        return wp_err(c, "laser beams %g is not valid; expected an integer 1..%d (all lasers of a "
                       "robot together)",
                    v[4], HAL_MAX_SCAN - beams);
    }
    if (!(v[5] > 0.02 && v[5] <= 1000.0)) {
        return wp_err(c, "laser range %g is not valid; expected MAX in (0.02, 1000] metres", v[5]);
    }
    if (r->desc.n_sensors >= HAL_MAX_SENSORS) {
        return wp_err(c, "robot %s has %d sensors already; expected at most %d", r->name,
                    r->desc.n_sensors, HAL_MAX_SENSORS);
    }
    int i = r->desc.n_sensors++;
    hal_sensor_desc *d = &r->desc.sensor[i];
    d->kind = HAL_LASER;
    d->x = v[0];
    d->y = v[1];
    d->heading = v[2] * M_PI / 180.0;
    d->beam = v[3] * M_PI / 180.0;
    d->n_beams = (uint16_t)v[4];
    d->range_min = 0.02;
    d->range_max = v[5];
    r->sensor[i] = sim_sensor_defaults(HAL_LASER);
    return 0;
}

static int count_kind(const hal_robot_desc *d, hal_sensor_kind k)
{
    int n = 0;
    for (int i = 0; i < d->n_sensors; i++) {
        n += d->sensor[i].kind == k;
    }
    return n;
}

/* sonar-ring ROBOT rear: a Pioneer's rear sonar ring (its 8 sonars appended
 * to the robot's sensors: the 16 sonars of ARIA's p2dx.p / p3dx.p). */
int wp_sonar_ring(wp_ctx *c, char **tok, int n)
{
    static const char *usage = "sonar-ring ROBOT rear";
    if (n != 3) {
        return wp_count_err(c, "sonar-ring", n - 1, "2", usage);
    }
    world_robot *r = robot_ref(c, "sonar-ring", tok[1]);
    if (!r) {
        return -1;
    }
    if (strcmp(tok[2], "rear") != 0) {
        return wp_err(c, "sonar ring '%s' is not known; expected 'rear' ('%s')", tok[2], usage);
    }
    if (strcmp(r->desc.model, "pioneer2dx") != 0) {
        return wp_err(c, "robot %s is a %s; expected a pioneer2dx (only a Pioneer has a rear ring)",
                    r->name, r->desc.model);
    }
    if (count_kind(&r->desc, HAL_SONAR) > 8) {
        return wp_err(c, "robot %s has its rear sonar ring already; expected one sonar-ring line",
                    r->name);
    }
    int first = hal_robot_add_pioneer_rear_sonars(&r->desc);
    if (first < 0) {
        return wp_err(c, "robot %s has %d sensors already; expected at most %d with the ring's %d",
                    r->name, r->desc.n_sensors, HAL_MAX_SENSORS, HAL_PIONEER_REAR_SONARS);
    }
    for (int i = first; i < r->desc.n_sensors; i++) {
        r->sensor[i] = sim_sensor_defaults(HAL_SONAR);
    }
    return 0;
}

/* pose ROBOT noise SX SY SDEG | pose ROBOT odometry [noise K] [slip S] | pose ROBOT truth */
int wp_pose(wp_ctx *c, char **tok, int n)
{
    static const char *usage =
        "pose ROBOT noise SX SY SDEG | pose ROBOT odometry [noise K] [slip S] | pose ROBOT truth";
    if (n < 3) {
        return wp_err(c, "pose takes a robot and a model; expected '%s'", usage);
    }
    world_robot *r = robot_ref(c, "pose", tok[1]);
    if (!r) {
        return -1;
    }
    sim_pose_params p = sim_pose_defaults();
    if (strcmp(tok[2], "truth") == 0 && n == 3) {
        p.sigma_x = p.sigma_y = p.sigma_theta_deg = 0.0;
    } else if (strcmp(tok[2], "noise") == 0) {
        double v[3];
        if (n != 6) {
            return wp_count_err(c, "pose noise", n - 3, "3", "pose ROBOT noise SX SY SDEG");
        }
        if (wp_nums(c, tok + 3, 3, v, "pose ROBOT noise SX SY SDEG") != 0) {
            return -1;
        }
        if (v[0] < 0 || v[1] < 0 || v[2] < 0) {
            return wp_err(c, "pose noise %g %g %g has a negative sigma; expected SX, SY (m) and "
                           "SDEG (degrees) >= 0",
                        v[0], v[1], v[2]);
        }
        p.sigma_x = v[0];
        p.sigma_y = v[1];
        p.sigma_theta_deg = v[2];
    } else if (strcmp(tok[2], "odometry") == 0 && (n - 3) % 2 == 0) {
        p.mode = SIM_POSE_ODOMETRY;
        for (int t = 3; t + 1 < n; t += 2) {
            double v;
            int is_noise = strcmp(tok[t], "noise") == 0, is_slip = strcmp(tok[t], "slip") == 0;
            if (!is_noise && !is_slip) {
                return wp_err(c, "pose odometry key '%s' is not known; expected noise or slip",
                            tok[t]);
            }
            if (wp_num(tok[t + 1], &v) != 0 || v < 0 || (is_slip && v > 1)) {
                return wp_err(c, "pose odometry %s '%s' is not valid; expected %s", tok[t],
                            tok[t + 1], is_slip ? "slip in 0..1" : "noise >= 0 (sqrt(m))");
            }
            if (is_noise) {
                p.odo_noise = v;
            } else {
                p.odo_slip = v;
            }
        }
    } else {
        return wp_err(c, "pose model '%s' (with %d values) is not valid; expected '%s'", tok[2],
                    n - 3, usage);
    }
    r->pose = p;
    return 0;
}
