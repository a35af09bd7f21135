/*
 * cone_geom.h: the nearest point of a shape inside a sonar's beam, a wedge
 * with its apex at the transducer (Moravec & Elfes' wedge; Leonard &
 * Durrant-Whyte: the first echo comes from the nearest surface inside the
 * beam). Pure geometry in double precision, metres and radians.
 *
 * Each function returns the distance from the apex to the shape's nearest
 * point within the wedge (INFINITY when no point of the shape lies in it)
 * and the cosine of the incidence there, the angle between the line from
 * the apex and the surface's normal, which decides specular loss:
 *   - the foot of the perpendicular on a flat face, or the point of a
 *     circle on the line to its centre: normal incidence, cos 1;
 *   - a corner (an end of a segment): it echoes whatever the angle (a wall's
 *     free end, a box's corner), cos 1;
 *   - a point where the shape leaves the wedge's edge: the incidence of the
 *     beam's edge on the face there.
 * On a flat face the nearest point within the wedge is also the point of
 * least incidence, so if it does not echo no point of that face does.
 */
#ifndef CONE_GEOM_H
#define CONE_GEOM_H

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double ox, oy;   /* apex */
    double ax, ay;   /* unit axis */
    double lx, ly;   /* unit direction of the edge at axis + half */
    double rx, ry;   /* unit direction of the edge at axis - half */
    double cos_half; /* cos(half) */
} cone_wedge;

/* half in (0, pi/2): the half beam width. */
cone_wedge cone_wedge_make(double ox, double oy, double axis, double half);
int cone_wedge_contains_dir(const cone_wedge *w, double dx, double dy);

double cone_segment(const cone_wedge *w, double ax, double ay, double bx, double by,
                    double *cos_inc);
double cone_circle(const cone_wedge *w, double cx, double cy, double r, double *cos_inc);

/* The box (x0, y0)..(x1, y1) holding the wedge's part within range. */
void cone_wedge_bounds(const cone_wedge *w, double range, double *x0, double *y0, double *x1,
                       double *y1);

#ifdef __cplusplus
}
#endif

#endif /* CONE_GEOM_H */
