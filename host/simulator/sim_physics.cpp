// sim_physics.cpp: the Box2D 2.4 side of the simulator behind the C
// interface of sim_physics.h. The only C++ in the simulator; nothing here
// throws (allocation failures end in a NULL from sim_physics_create).

#include "host/simulator/sim_physics.h"

#include "host/simulator/cone_geom.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <new>
#include <vector>

namespace {

// Fixture user data: 0 for static geometry, robot index + 1 for robots.
inline int robot_of(b2Fixture *f)
{
    return static_cast<int>(f->GetUserData().pointer) - 1;
}

class Listener : public b2ContactListener {
public:
    std::vector<uint32_t> *begins = nullptr;
    std::vector<uint32_t> *robot_begins = nullptr; // those with another robot
    void BeginContact(b2Contact *c) override
    {
        int a = robot_of(c->GetFixtureA()), b = robot_of(c->GetFixtureB());
        if (a >= 0) {
            (*begins)[static_cast<size_t>(a)]++;
        }
        if (b >= 0) {
            (*begins)[static_cast<size_t>(b)]++;
        }
        if (a >= 0 && b >= 0) {
            (*robot_begins)[static_cast<size_t>(a)]++;
            (*robot_begins)[static_cast<size_t>(b)]++;
        }
    }
};

// ---- the raycast index ----
//
// Box2D's own world raycast walks the broadphase tree, whose quality
// suffers from the bounds' long walls and grows worse with the world: in
// the benchmark's tiled worlds a 5 m sonar ray visited ~40 tree nodes in a
// 40 x 40 m world and ~87 in a 160 x 160 m one to test the same ~1.5
// shapes, so the cost of a robot's step grew with the size of the world
// (and so with the number of robots at a constant density). Rays are cast
// here against a uniform grid instead: the static geometry is binned once
// (one entry per shape child, so a chain loop's edges one by one, an edge
// only in the cells it crosses), the robots whenever they move (after every
// step, set_pose and add_robot). A ray walks the cells it crosses from its
// origin and stops after the cell holding the nearest hit so far: its cost
// depends on what is near it, not on how big the world is or how many
// robots are elsewhere. The exact tests are Box2D's own (b2Fixture::RayCast
// with the same input), so the hits are those Box2D's world raycast finds
// (when two shapes are hit at exactly the same distance, the first found
// is kept: which one may differ from Box2D's). Things outside the grid
// (the bounds plus a margin) are in an outside list that rays leaving the
// grid also test. Everything here is deterministic: the bins are built in
// fixture and robot order.

constexpr double kGridMargin = 1.0;     // m round the bounds
constexpr double kCellMin = 1.0;        // m
constexpr double kCellMax = 2.0;        // m
constexpr long kMaxCells = 1L << 18;    // cells are enlarged beyond this
constexpr double kBinSlack = 1e-3;      // m: items are binned this much wider

struct RayItem {
    b2Fixture *fixture = nullptr;
    int child = 0;
    int robot = -1; // -1: static
    b2AABB box;     // world frame, the shape's own grown by kBinSlack
};

// The item's box: the shape child's AABB at xf, grown by kBinSlack so that
// rounding never culls a hit on its rim.
void item_box(RayItem &it, const b2Transform &xf)
{
    it.fixture->GetShape()->ComputeAABB(&it.box, xf, it.child);
    b2Vec2 g(static_cast<float>(kBinSlack), static_cast<float>(kBinSlack));
    it.box.lowerBound -= g;
    it.box.upperBound += g;
}

struct RayGrid {
    double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0; // the grid's rectangle
    double cell = 1.0, inv = 1.0;
    int nx = 1, ny = 1;
    // static geometry: cell c holds static_items[static_start[c] .. static_start[c + 1])
    std::vector<RayItem> statics;
    std::vector<int> static_start, static_items, static_outside;
    // robots, rebinned when they move: cell c's list starts at robot_head[c]
    // when robot_stamp[c] == epoch (else it is empty), goes on by entry_next
    std::vector<RayItem> robots;
    std::vector<uint32_t> robot_stamp;
    std::vector<int> robot_head;
    std::vector<int> entry_next, entry_robot, robot_outside;
    uint32_t epoch = 0;

    bool inside(const b2AABB &b) const
    {
        return b.lowerBound.x >= x0 && b.lowerBound.y >= y0 && b.upperBound.x <= x1 &&
               b.upperBound.y <= y1;
    }
    // The cells (inclusive ranges) overlapping box b; false if none.
    bool cells_of(const b2AABB &b, int *i0, int *j0, int *i1, int *j1) const
    {
        double lx = (b.lowerBound.x - x0) * inv, ly = (b.lowerBound.y - y0) * inv;
        double ux = (b.upperBound.x - x0) * inv, uy = (b.upperBound.y - y0) * inv;
        if (ux < 0.0 || uy < 0.0 || lx >= nx || ly >= ny) {
            return false;
        }
        *i0 = std::max(0, static_cast<int>(std::floor(lx)));
        *j0 = std::max(0, static_cast<int>(std::floor(ly)));
        *i1 = std::min(nx - 1, static_cast<int>(std::floor(ux)));
        *j1 = std::min(ny - 1, static_cast<int>(std::floor(uy)));
        return true;
    }
};

// The segment a-b (grown by r) may touch cell (i, j) of g (separating axis).
bool seg_touches_cell(const RayGrid &g, const b2Vec2 &a, const b2Vec2 &b, double r, int i, int j)
{
    double cx = g.x0 + (i + 0.5) * g.cell, cy = g.y0 + (j + 0.5) * g.cell;
    double h = 0.5 * g.cell + r;
    double dx = static_cast<double>(b.x) - a.x, dy = static_cast<double>(b.y) - a.y;
    double len = std::hypot(dx, dy);
    if (len <= 0.0) {
        return true;
    }
    double nx = -dy / len, ny = dx / len; // the segment's normal
    double sep = std::fabs(nx * (a.x - cx) + ny * (a.y - cy)) - h * (std::fabs(nx) + std::fabs(ny));
    return sep <= 0.0;
}

// The edge of a static item, if it is one (an edge shape or a chain's child).
bool item_edge(const RayItem &it, b2Vec2 *a, b2Vec2 *b, double *r)
{
    const b2Shape *sh = it.fixture->GetShape();
    b2EdgeShape e;
    if (sh->GetType() == b2Shape::e_edge) {
        e = *static_cast<const b2EdgeShape *>(sh);
    } else if (sh->GetType() == b2Shape::e_chain) {
        static_cast<const b2ChainShape *>(sh)->GetChildEdge(&e, it.child);
    } else {
        return false;
    }
    const b2Transform &xf = it.fixture->GetBody()->GetTransform();
    *a = b2Mul(xf, e.m_vertex1);
    *b = b2Mul(xf, e.m_vertex2);
    *r = sh->m_radius + kBinSlack;
    return true;
}

// Build the grid over the bounds (w x h) and bin every fixture of body g.
// May throw std::bad_alloc.
void grid_build_static(RayGrid &grid, double w, double h, b2Body *g)
{
    for (b2Fixture *f = g->GetFixtureList(); f; f = f->GetNext()) {
        for (int c = 0; c < f->GetShape()->GetChildCount(); c++) {
            RayItem it;
            it.fixture = f;
            it.child = c;
            item_box(it, g->GetTransform());
            grid.statics.push_back(it);
        }
    }
    grid.x0 = -kGridMargin;
    grid.y0 = -kGridMargin;
    double gw = w + 2.0 * kGridMargin, gh = h + 2.0 * kGridMargin;
    // about one static item per cell, within [kCellMin, kCellMax]
    double n = static_cast<double>(std::max<size_t>(grid.statics.size(), 1));
    double cell = std::min(kCellMax, std::max(kCellMin, std::sqrt(gw * gh / n)));
    for (;;) {
        grid.nx = std::max(1, static_cast<int>(std::ceil(gw / cell)));
        grid.ny = std::max(1, static_cast<int>(std::ceil(gh / cell)));
        if (static_cast<long>(grid.nx) * grid.ny <= kMaxCells) {
            break;
        }
        cell *= 1.25;
    }
    grid.cell = cell;
    grid.inv = 1.0 / cell;
    grid.x1 = grid.x0 + grid.nx * cell;
    grid.y1 = grid.y0 + grid.ny * cell;
    size_t cells = static_cast<size_t>(grid.nx) * static_cast<size_t>(grid.ny);
    // two passes: count per cell, then fill (compressed rows)
    std::vector<int> count(cells + 1, 0);
    for (int pass = 0; pass < 2; pass++) {
        for (size_t k = 0; k < grid.statics.size(); k++) {
            const RayItem &it = grid.statics[k];
            if (pass == 0 && !grid.inside(it.box)) {
                grid.static_outside.push_back(static_cast<int>(k));
            }
            int i0, j0, i1, j1;
            if (!grid.cells_of(it.box, &i0, &j0, &i1, &j1)) {
                continue;
            }
            b2Vec2 a, b;
            double r;
            bool edge = item_edge(it, &a, &b, &r);
            for (int j = j0; j <= j1; j++) {
                for (int i = i0; i <= i1; i++) {
                    if (edge && !seg_touches_cell(grid, a, b, r, i, j)) {
                        continue;
                    }
                    size_t c = static_cast<size_t>(j) * static_cast<size_t>(grid.nx) + static_cast<size_t>(i);
                    if (pass == 0) {
                        count[c + 1]++;
                    } else {
                        grid.static_items[static_cast<size_t>(count[c]++)] = static_cast<int>(k);
                    }
                }
            }
        }
        if (pass == 0) {
            for (size_t c = 0; c < cells; c++) {
                count[c + 1] += count[c];
            }
            grid.static_start = count;
            grid.static_items.assign(static_cast<size_t>(count[cells]), 0);
        }
    }
    grid.robot_stamp.assign(cells, 0);
    grid.robot_head.assign(cells, -1);
}

// Room for a robot of bounding radius r in the per-step bins, so that
// grid_bin_robots never allocates (it runs in every step). May throw
// std::bad_alloc.
void grid_reserve_robot(RayGrid &grid, double r)
{
    size_t side = static_cast<size_t>(std::ceil((2.0 * r + 2.0 * kBinSlack) * grid.inv)) + 1;
    size_t entries = grid.entry_robot.capacity() + side * side;
    grid.robots.reserve(grid.robots.size() + 1);
    grid.robot_outside.reserve(grid.robots.size() + 1);
    grid.entry_next.reserve(entries);
    grid.entry_robot.reserve(entries);
}

// Rebin the robots at their current poses (no allocation once every robot
// has its grid_reserve_robot).
void grid_bin_robots(RayGrid &grid, const std::vector<b2Body *> &bodies)
{
    if (++grid.epoch == 0) { // wrapped: every stamp would be stale anyway
        std::fill(grid.robot_stamp.begin(), grid.robot_stamp.end(), 0u);
        grid.epoch = 1;
    }
    grid.entry_next.clear();
    grid.entry_robot.clear();
    grid.robot_outside.clear();
    grid.robots.resize(bodies.size());
    for (size_t k = 0; k < bodies.size(); k++) {
        RayItem &it = grid.robots[k];
        it.fixture = bodies[k]->GetFixtureList();
        it.child = 0;
        it.robot = static_cast<int>(k);
        item_box(it, bodies[k]->GetTransform());
        if (!grid.inside(it.box)) {
            grid.robot_outside.push_back(static_cast<int>(k));
        }
        int i0, j0, i1, j1;
        if (!grid.cells_of(it.box, &i0, &j0, &i1, &j1)) {
            continue;
        }
        for (int j = j0; j <= j1; j++) {
            for (int i = i0; i <= i1; i++) {
                size_t c = static_cast<size_t>(j) * static_cast<size_t>(grid.nx) + static_cast<size_t>(i);
                if (grid.robot_stamp[c] != grid.epoch) {
                    grid.robot_stamp[c] = grid.epoch;
                    grid.robot_head[c] = -1;
                }
                grid.entry_next.push_back(grid.robot_head[c]);
                grid.entry_robot.push_back(static_cast<int>(k));
                grid.robot_head[c] = static_cast<int>(grid.entry_robot.size()) - 1;
            }
        }
    }
}

// The nearest hit of the ray p1-p2 found so far, and its test.
class RayQuery {
public:
    b2Vec2 p1, p2;
    int exclude = -1;
    const RayItem *hit = nullptr;
    b2Vec2 normal{0.0f, 0.0f};
    float fraction = 1.0f;

    RayQuery(const b2Vec2 &a, const b2Vec2 &b, int ex) : p1(a), p2(b), exclude(ex)
    {
        b2Vec2 r = p2 - p1;
        r.Normalize();
        v_ = b2Cross(1.0f, r);
        abs_v_ = b2Abs(v_);
        clip();
    }
    // The same culling as b2DynamicTree::RayCast, then the shape's own test.
    void test(const RayItem &it)
    {
        if (it.robot >= 0 && it.robot == exclude) {
            return;
        }
        if (!b2TestOverlap(it.box, seg_)) {
            return;
        }
        b2Vec2 c = it.box.GetCenter(), h = it.box.GetExtents();
        if (b2Abs(b2Dot(v_, p1 - c)) - b2Dot(abs_v_, h) > 0.0f) {
            return;
        }
        b2RayCastInput in;
        in.p1 = p1;
        in.p2 = p2;
        in.maxFraction = fraction;
        b2RayCastOutput out;
        if (it.fixture->RayCast(&out, in, it.child) && (!hit || out.fraction < fraction)) {
            hit = &it;
            normal = out.normal;
            fraction = out.fraction;
            clip();
        }
    }

private:
    b2Vec2 v_, abs_v_;
    b2AABB seg_;
    void clip()
    {
        b2Vec2 t = p1 + fraction * (p2 - p1);
        seg_.lowerBound = b2Min(p1, t);
        seg_.upperBound = b2Max(p1, t);
    }
};

// Test every item binned in cell c: the static ones, then the robots (a
// RayQuery or a ConeQuery: anything with test(const RayItem &)).
template <class Query> void grid_cell_test(const RayGrid &g, size_t c, Query &q)
{
    for (int k = g.static_start[c]; k < g.static_start[c + 1]; k++) {
        q.test(g.statics[static_cast<size_t>(g.static_items[static_cast<size_t>(k)])]);
    }
    if (g.robot_stamp[c] == g.epoch) {
        for (int e = g.robot_head[c]; e >= 0; e = g.entry_next[static_cast<size_t>(e)]) {
            q.test(g.robots[static_cast<size_t>(g.entry_robot[static_cast<size_t>(e)])]);
        }
    }
}

// Walk the cells the ray crosses, nearest first (Amanatides & Woo).
void grid_raycast(const RayGrid &g, RayQuery &q)
{
    double ox = q.p1.x, oy = q.p1.y;
    double dx = static_cast<double>(q.p2.x) - ox, dy = static_cast<double>(q.p2.y) - oy;
    // clip the parameter range [0, 1] to the grid's rectangle
    double t0 = 0.0, t1 = 1.0;
    const double lo[2] = {g.x0, g.y0}, hi[2] = {g.x1, g.y1}, o[2] = {ox, oy}, d[2] = {dx, dy};
    for (int a = 0; a < 2 && t0 <= t1; a++) {
        if (d[a] == 0.0) {
            if (o[a] < lo[a] || o[a] > hi[a]) {
                t1 = -1.0;
            }
            continue;
        }
        double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
        if (ta > tb) {
            std::swap(ta, tb);
        }
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    if (!(t0 <= t1) || t0 > 0.0 || t1 < 1.0) { // (partly) outside the grid
        for (int k : g.static_outside) {
            q.test(g.statics[static_cast<size_t>(k)]);
        }
        for (int k : g.robot_outside) {
            q.test(g.robots[static_cast<size_t>(k)]);
        }
    }
    if (!(t0 <= t1)) {
        return;
    }
    double sx = (ox + t0 * dx - g.x0) * g.inv, sy = (oy + t0 * dy - g.y0) * g.inv;
    int i = std::min(g.nx - 1, std::max(0, static_cast<int>(std::floor(sx))));
    int j = std::min(g.ny - 1, std::max(0, static_cast<int>(std::floor(sy))));
    int si = dx > 0.0 ? 1 : (dx < 0.0 ? -1 : 0), sj = dy > 0.0 ? 1 : (dy < 0.0 ? -1 : 0);
    const double inf = HUGE_VAL;
    // parameter at the next vertical / horizontal cell boundary, and per cell
    double tx = si == 0 ? inf : (g.x0 + (i + (si > 0 ? 1 : 0)) * g.cell - ox) / dx;
    double ty = sj == 0 ? inf : (g.y0 + (j + (sj > 0 ? 1 : 0)) * g.cell - oy) / dy;
    double ddx = si == 0 ? inf : g.cell / std::fabs(dx), ddy = sj == 0 ? inf : g.cell / std::fabs(dy);
    // a hit this far (in parameter units) before a cell's exit is final
    double slack = kBinSlack / std::sqrt(dx * dx + dy * dy);
    for (;;) {
        grid_cell_test(g, static_cast<size_t>(j) * static_cast<size_t>(g.nx) + static_cast<size_t>(i), q);
        double exit = std::min(tx, ty);
        if (exit >= t1 || (q.hit && static_cast<double>(q.fraction) + slack <= exit)) {
            return;
        }
        if (tx < ty) {
            i += si;
            tx += ddx;
        } else {
            j += sj;
            ty += ddy;
        }
        if (i < 0 || j < 0 || i >= g.nx || j >= g.ny) {
            return;
        }
    }
}

// ---- the exact sonar cone ----

// The nearest point of an item within the wedge (cone_geom.h): its distance
// (INFINITY: none) and the cosine of the incidence there.
double item_in_wedge(const RayItem &it, const cone_wedge &w, double *cos_inc)
{
    const b2Shape *sh = it.fixture->GetShape();
    const b2Transform &xf = it.fixture->GetBody()->GetTransform();
    switch (sh->GetType()) {
    case b2Shape::e_circle: {
        const b2CircleShape *c = static_cast<const b2CircleShape *>(sh);
        b2Vec2 p = b2Mul(xf, c->m_p);
        return cone_circle(&w, p.x, p.y, c->m_radius, cos_inc);
    }
    case b2Shape::e_polygon: {
        const b2PolygonShape *g = static_cast<const b2PolygonShape *>(sh);
        double best = INFINITY;
        for (int k = 0; k < g->m_count; k++) {
            b2Vec2 a = b2Mul(xf, g->m_vertices[k]), b = b2Mul(xf, g->m_vertices[(k + 1) % g->m_count]);
            double c, d = cone_segment(&w, a.x, a.y, b.x, b.y, &c);
            if (d < best) {
                best = d;
                *cos_inc = c;
            }
        }
        return best;
    }
    default: {
        b2Vec2 a, b;
        double r;
        if (!item_edge(it, &a, &b, &r)) {
            return INFINITY;
        }
        return cone_segment(&w, a.x, a.y, b.x, b.y, cos_inc);
    }
    }
}

// The nearest echo within the wedge so far, and its test of one item.
struct ConeQuery {
    cone_wedge w;
    int exclude = -1;
    double cos_min = -1.0;
    double best = INFINITY; // the nearest echo
    double limit = 0.0;     // nothing beyond this counts
    int lost = 0;           // nearer points lost to specular reflection
    b2AABB box;             // the wedge's bounds within limit

    void test(const RayItem &it)
    {
        if ((it.robot >= 0 && it.robot == exclude) || !b2TestOverlap(it.box, box)) {
            return;
        }
        double c = 1.0, d = item_in_wedge(it, w, &c);
        if (!(d <= limit) || d >= best) {
            return;
        }
        if (c < cos_min) {
            lost++;
            return;
        }
        best = d;
    }
};

void grid_cone(const RayGrid &g, ConeQuery &q)
{
    double x0, y0, x1, y1;
    cone_wedge_bounds(&q.w, q.limit, &x0, &y0, &x1, &y1);
    q.box.lowerBound.Set(static_cast<float>(x0 - kBinSlack), static_cast<float>(y0 - kBinSlack));
    q.box.upperBound.Set(static_cast<float>(x1 + kBinSlack), static_cast<float>(y1 + kBinSlack));
    if (!g.inside(q.box)) {
        for (int k : g.static_outside) {
            q.test(g.statics[static_cast<size_t>(k)]);
        }
        for (int k : g.robot_outside) {
            q.test(g.robots[static_cast<size_t>(k)]);
        }
    }
    int i0, j0, i1, j1;
    if (!g.cells_of(q.box, &i0, &j0, &i1, &j1)) {
        return;
    }
    // an item in several cells is tested in each: the test is cheap, and
    // its result the same
    for (int j = j0; j <= j1; j++) {
        for (int i = i0; i <= i1; i++) {
            grid_cell_test(g, static_cast<size_t>(j) * static_cast<size_t>(g.nx) + static_cast<size_t>(i), q);
        }
    }
}

} // namespace

struct sim_physics {
    b2World world{b2Vec2(0.0f, 0.0f)};
    b2Body *ground = nullptr;
    std::vector<b2Body *> robots;
    std::vector<uint32_t> begins;
    std::vector<uint32_t> robot_begins;
    Listener listener;
    RayGrid grid;
};

static void add_edge(b2Body *g, double x1, double y1, double x2, double y2)
{
    b2EdgeShape e;
    e.SetTwoSided(b2Vec2(static_cast<float>(x1), static_cast<float>(y1)),
                  b2Vec2(static_cast<float>(x2), static_cast<float>(y2)));
    b2FixtureDef fd;
    fd.shape = &e;
    fd.friction = 0.3f;
    g->CreateFixture(&fd);
}

static void add_obj(b2Body *g, const world_obj *o)
{
    b2FixtureDef fd;
    fd.friction = 0.3f;
    switch (o->kind) {
    case WORLD_WALL:
        add_edge(g, o->a.x, o->a.y, o->b.x, o->b.y);
        break;
    case WORLD_BOX: {
        b2PolygonShape s;
        s.SetAsBox(static_cast<float>(o->w / 2), static_cast<float>(o->h / 2),
                   b2Vec2(static_cast<float>(o->c.x), static_cast<float>(o->c.y)),
                   static_cast<float>(o->deg * M_PI / 180.0));
        fd.shape = &s;
        g->CreateFixture(&fd);
        break;
    }
    case WORLD_CIRCLE: {
        b2CircleShape s;
        s.m_p.Set(static_cast<float>(o->c.x), static_cast<float>(o->c.y));
        s.m_radius = static_cast<float>(o->r);
        fd.shape = &s;
        g->CreateFixture(&fd);
        break;
    }
    case WORLD_POLYGON: {
        // a chain loop, counter-clockwise so its one-sided edges face out
        std::vector<b2Vec2> v(static_cast<size_t>(o->n));
        bool ccw = geom_poly_area(o->v, o->n) > 0.0;
        for (int i = 0; i < o->n; i++) {
            const geom_vec &p = o->v[ccw ? i : o->n - 1 - i];
            v[static_cast<size_t>(i)].Set(static_cast<float>(p.x), static_cast<float>(p.y));
        }
        b2ChainShape s;
        s.CreateLoop(v.data(), o->n);
        fd.shape = &s;
        g->CreateFixture(&fd);
        break;
    }
    }
}

extern "C" {

sim_physics *sim_physics_create(const world_t *w)
{
    sim_physics *p = new (std::nothrow) sim_physics;
    if (!p) {
        return nullptr;
    }
    p->world.SetAllowSleeping(false);
    p->listener.begins = &p->begins;
    p->listener.robot_begins = &p->robot_begins;
    p->world.SetContactListener(&p->listener);
    b2BodyDef bd;
    bd.type = b2_staticBody;
    p->ground = p->world.CreateBody(&bd);
    double W = w->width, H = w->height;
    add_edge(p->ground, 0, 0, W, 0);
    add_edge(p->ground, W, 0, W, H);
    add_edge(p->ground, W, H, 0, H);
    add_edge(p->ground, 0, H, 0, 0);
    for (int i = 0; i < w->n_obj; i++) {
        add_obj(p->ground, &w->obj[i]);
    }
    try {
        grid_build_static(p->grid, W, H, p->ground);
    } catch (const std::bad_alloc &) {
        delete p;
        return nullptr;
    }
    return p;
}

void sim_physics_destroy(sim_physics *p)
{
    delete p;
}

int sim_physics_add_robot(sim_physics *p, const hal_robot_desc *d, double x, double y,
                          double theta)
{
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    bd.position.Set(static_cast<float>(x), static_cast<float>(y));
    bd.angle = static_cast<float>(theta);
    bd.allowSleep = false;
    b2Body *b = p->world.CreateBody(&bd);
    int index = static_cast<int>(p->robots.size());
    b2FixtureDef fd;
    fd.density = 20.0f; // ~ 3 kg for a Pioneer-sized body; only ratios matter
    fd.friction = 0.3f;
    fd.userData.pointer = static_cast<uintptr_t>(index + 1);
    b2PolygonShape poly;
    b2CircleShape circle;
    if (d->n_footprint >= 3) {
        b2Vec2 v[HAL_MAX_FOOTPRINT];
        for (int i = 0; i < d->n_footprint; i++) {
            v[i].Set(static_cast<float>(d->footprint[i][0]), static_cast<float>(d->footprint[i][1]));
        }
        poly.Set(v, d->n_footprint);
        fd.shape = &poly;
    } else {
        circle.m_radius = static_cast<float>(d->radius);
        fd.shape = &circle;
    }
    b->CreateFixture(&fd);
    // the body's bounding radius about its origin, for the raycast bins
    double r = 0.0;
    if (d->n_footprint >= 3) {
        for (int i = 0; i < poly.m_count; i++) {
            r = std::max(r, static_cast<double>(poly.m_vertices[i].Length()));
        }
        r += poly.m_radius;
    } else {
        r = circle.m_radius;
    }
    try {
        p->robots.reserve(p->robots.size() + 1);
        p->begins.reserve(p->begins.size() + 1);
        p->robot_begins.reserve(p->robot_begins.size() + 1);
        grid_reserve_robot(p->grid, r);
    } catch (const std::bad_alloc &) {
        p->world.DestroyBody(b);
        return -1;
    }
    p->robots.push_back(b);
    p->begins.push_back(0);
    p->robot_begins.push_back(0);
    grid_bin_robots(p->grid, p->robots);
    return index;
}

int sim_physics_n_robots(const sim_physics *p)
{
    return static_cast<int>(p->robots.size());
}

void sim_physics_set_pose(sim_physics *p, int robot, double x, double y, double theta)
{
    b2Body *b = p->robots[static_cast<size_t>(robot)];
    b->SetTransform(b2Vec2(static_cast<float>(x), static_cast<float>(y)),
                    static_cast<float>(theta));
    b->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
    b->SetAngularVelocity(0.0f);
    grid_bin_robots(p->grid, p->robots);
}

void sim_physics_set_velocity(sim_physics *p, int robot, double v, double w, double dt)
{
    b2Body *b = p->robots[static_cast<size_t>(robot)];
    // The drive turns the body about its origin (the axle's centre); Box2D
    // moves the centre of mass, which may lie elsewhere (the Pioneer's lies
    // 3.5 cm behind the axle): v_com = v_origin + w x (com - origin). All at
    // the heading of the middle of the step.
    double a = static_cast<double>(b->GetAngle()) + 0.5 * w * dt;
    double c = std::cos(a), s = std::sin(a);
    const b2Vec2 &lc = b->GetLocalCenter();
    double rx = c * lc.x - s * lc.y, ry = s * lc.x + c * lc.y;
    b->SetLinearVelocity(b2Vec2(static_cast<float>(v * c - w * ry), static_cast<float>(v * s + w * rx)));
    b->SetAngularVelocity(static_cast<float>(w));
}

void sim_physics_step(sim_physics *p, double dt, int vi, int pi)
{
    p->world.Step(static_cast<float>(dt), vi, pi);
    grid_bin_robots(p->grid, p->robots);
}

void sim_physics_pose(const sim_physics *p, int robot, double *x, double *y, double *theta)
{
    const b2Body *b = p->robots[static_cast<size_t>(robot)];
    const b2Vec2 &q = b->GetPosition();
    *x = q.x;
    *y = q.y;
    double a = std::remainder(static_cast<double>(b->GetAngle()), 2.0 * M_PI);
    *theta = a <= -M_PI ? a + 2.0 * M_PI : a;
}

void sim_physics_velocity(const sim_physics *p, int robot, double *vx, double *vy, double *w)
{
    const b2Body *b = p->robots[static_cast<size_t>(robot)];
    b2Vec2 v = b->GetLinearVelocityFromLocalPoint(b2Vec2(0.0f, 0.0f)); // the origin's
    *vx = v.x;
    *vy = v.y;
    *w = b->GetAngularVelocity();
}

int sim_physics_contacts(const sim_physics *p, int robot, double *angles, int max)
{
    const b2Body *b = p->robots[static_cast<size_t>(robot)];
    int n = 0;
    for (const b2ContactEdge *e = b->GetContactList(); e; e = e->next) {
        const b2Contact *c = e->contact;
        if (!c->IsTouching()) {
            continue;
        }
        b2WorldManifold m;
        c->GetWorldManifold(&m);
        // the normal points from fixture A to fixture B
        double nx = m.normal.x, ny = m.normal.y;
        if (c->GetFixtureB()->GetBody() == b) {
            nx = -nx;
            ny = -ny;
        }
        if (n < max) {
            angles[n] = std::atan2(ny, nx);
        }
        n++;
    }
    return n;
}

uint32_t sim_physics_contact_begins(const sim_physics *p, int robot)
{
    return p->begins[static_cast<size_t>(robot)];
}

uint32_t sim_physics_robot_contact_begins(const sim_physics *p, int robot)
{
    return p->robot_begins[static_cast<size_t>(robot)];
}

int sim_raycast(const sim_physics *p, double x, double y, double angle, double max, int exclude,
                sim_ray_hit *hit)
{
    if (!(max > 0.0)) {
        return 0;
    }
    double c = std::cos(angle), s = std::sin(angle);
    b2Vec2 a(static_cast<float>(x), static_cast<float>(y));
    b2Vec2 b(static_cast<float>(x + max * c), static_cast<float>(y + max * s));
    if ((b - a).LengthSquared() <= 0.0f) {
        return 0;
    }
    RayQuery q(a, b, exclude);
    grid_raycast(p->grid, q);
    if (!q.hit) {
        return 0;
    }
    hit->dist = static_cast<double>(q.fraction) * static_cast<double>((b - a).Length());
    hit->nx = q.normal.x;
    hit->ny = q.normal.y;
    hit->dx = c;
    hit->dy = s;
    hit->robot = q.hit->robot;
    return 1;
}

int sim_cone(const sim_physics *p, double x, double y, double axis, double half, double max,
             int exclude, double cos_min, double *dist, int *lost)
{
    ConeQuery q;
    q.w = cone_wedge_make(x, y, axis, half);
    q.exclude = exclude;
    q.cos_min = cos_min;
    q.limit = max;
    // The axis first: a face it meets and that echoes there has its nearest
    // point in the beam no farther, and no worse an incidence, so the rest
    // of the beam need be searched only that far.
    sim_ray_hit h;
    if (sim_raycast(p, x, y, axis, max, exclude, &h) &&
        -(h.dx * h.nx + h.dy * h.ny) >= cos_min) {
        q.limit = h.dist + 2.0 * kBinSlack;
    }
    grid_cone(p->grid, q);
    if (lost != nullptr) {
        *lost = q.lost;
    }
    if (!(q.best <= max)) {
        return 0;
    }
    *dist = q.best;
    return 1;
}

} // extern "C"
