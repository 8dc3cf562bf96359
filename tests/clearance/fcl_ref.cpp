// FCL 0.7 behind a C interface (fcl_ref.h): the clearance tests' and benchmark's reference.
#include "fcl_ref.h"

#include <fcl/fcl.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/triangle_distance.h>

#include <cmath>
#include <limits>
#include <memory>
#include <new>
#include <vector>

using Model = fcl::BVHModel<fcl::OBBRSSd>;

struct fcl_ref_model {
    Model bvh;
    std::vector<fcl::Vector3d> v; // a copy for the seeded query's first pair
    std::vector<fcl::Triangle> t;
};

namespace
{

fcl::Transform3d placement(const double rot[9], const double pos[3])
{
    fcl::Matrix3d r;
    r << rot[0], rot[1], rot[2], rot[3], rot[4], rot[5], rot[6], rot[7], rot[8];
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    tf.linear() = r;
    tf.translation() = fcl::Vector3d(pos[0], pos[1], pos[2]);
    return tf;
}

void clear(fcl_ref_result *out)
{
    const double nan = std::numeric_limits<double>::quiet_NaN();
    out->colliding = false;
    out->within = false;
    out->distance = INFINITY;
    for (int k = 0; k < 3; k++) {
        out->pa[k] = nan;
        out->pb[k] = nan;
    }
    out->tri_a = -1;
    out->tri_b = -1;
}

void from_distance(const fcl::DistanceResultd &r, fcl_ref_result *out)
{
    out->distance = r.min_distance;
    out->colliding = r.min_distance <= 0;
    out->tri_a = r.b1 == fcl::DistanceResultd::NONE ? -1 : r.b1;
    out->tri_b = r.b2 == fcl::DistanceResultd::NONE ? -1 : r.b2;
    if (out->tri_a >= 0) {
        for (int k = 0; k < 3; k++) {
            out->pa[k] = r.nearest_points[0][k];
            out->pb[k] = r.nearest_points[1][k];
        }
    }
}

fcl::DistanceRequestd exact_request()
{
    fcl::DistanceRequestd req;
    req.enable_nearest_points = true;
    req.enable_signed_distance = false;
    req.rel_err = 0;
    req.abs_err = 0;
    return req;
}

} // namespace

extern "C" {

fcl_ref_model *fcl_ref_model_new(const double *xyz, int nv, const int *tri, int nt)
{
    if (xyz == nullptr || tri == nullptr || nv < 3 || nt < 1) {
        return nullptr;
    }
    fcl_ref_model *m = new (std::nothrow) fcl_ref_model;
    if (m == nullptr) {
        return nullptr;
    }
    m->v.reserve(static_cast<size_t>(nv));
    for (int i = 0; i < nv; i++) {
        m->v.emplace_back(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    }
    m->t.reserve(static_cast<size_t>(nt));
    for (int i = 0; i < nt; i++) {
        for (int k = 0; k < 3; k++) {
            if (tri[3 * i + k] < 0 || tri[3 * i + k] >= nv) {
                delete m;
                return nullptr;
            }
        }
        m->t.emplace_back(static_cast<size_t>(tri[3 * i]), static_cast<size_t>(tri[3 * i + 1]),
                          static_cast<size_t>(tri[3 * i + 2]));
    }
    if (m->bvh.beginModel(nt, nv) != fcl::BVH_OK || m->bvh.addSubModel(m->v, m->t) != fcl::BVH_OK ||
        m->bvh.endModel() != fcl::BVH_OK) {
        delete m;
        return nullptr;
    }
    return m;
}

void fcl_ref_model_free(fcl_ref_model *m)
{
    delete m;
}

int fcl_ref_distance(const fcl_ref_model *a, const fcl_ref_model *b, const double rot[9],
                     const double pos[3], fcl_ref_result *out)
{
    const double id[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, zero[3] = {0, 0, 0};
    return fcl_ref_distance_placed(a, id, zero, b, rot, pos, out);
}

int fcl_ref_distance_placed(const fcl_ref_model *a, const double rot_a[9], const double pos_a[3],
                            const fcl_ref_model *b, const double rot_b[9], const double pos_b[3],
                            fcl_ref_result *out)
{
    clear(out);
    fcl::DistanceResultd res;
    fcl::distance(&a->bvh, placement(rot_a, pos_a), &b->bvh, placement(rot_b, pos_b),
                  exact_request(), res);
    from_distance(res, out);
    return 0;
}

int fcl_ref_distance_seeded(const fcl_ref_model *a, const fcl_ref_model *b, const double rot[9],
                            const double pos[3], int seed_a, int seed_b, fcl_ref_result *out)
{
    if (seed_a < 0 || seed_b < 0 || static_cast<size_t>(seed_a) >= a->t.size() ||
        static_cast<size_t>(seed_b) >= b->t.size()) {
        return fcl_ref_distance(a, b, rot, pos, out);
    }
    clear(out);
    const fcl::Transform3d tf = placement(rot, pos);
    const fcl::Triangle &ta = a->t[static_cast<size_t>(seed_a)];
    const fcl::Triangle &tb = b->t[static_cast<size_t>(seed_b)];
    fcl::Vector3d p, q;
    const double d = fcl::detail::TriangleDistance<double>::triDistance(
        a->v[ta[0]], a->v[ta[1]], a->v[ta[2]], tf * b->v[tb[0]], tf * b->v[tb[1]], tf * b->v[tb[2]],
        p, q);
    fcl::DistanceResultd res;
    res.update(d, &a->bvh, &b->bvh, seed_a, seed_b, p, q);
    fcl::distance(&a->bvh, fcl::Transform3d::Identity(), &b->bvh, tf, exact_request(), res);
    from_distance(res, out);
    return 0;
}

int fcl_ref_within(const fcl_ref_model *a, const fcl_ref_model *b, const double rot[9],
                   const double pos[3], double margin, fcl_ref_result *out)
{
    clear(out);
    fcl::DistanceResultd res(margin); // the upper bound FCL's traversal prunes against
    fcl::distance(&a->bvh, fcl::Transform3d::Identity(), &b->bvh, placement(rot, pos),
                  exact_request(), res);
    if (res.b1 != fcl::DistanceResultd::NONE && res.min_distance < margin) {
        from_distance(res, out);
        out->within = true;
    }
    return 0;
}

int fcl_ref_collide(const fcl_ref_model *a, const fcl_ref_model *b, const double rot[9],
                    const double pos[3], fcl_ref_result *out)
{
    clear(out);
    fcl::CollisionRequestd req;
    req.num_max_contacts = 1;
    req.enable_contact = false;
    fcl::CollisionResultd res;
    fcl::collide(&a->bvh, fcl::Transform3d::Identity(), &b->bvh, placement(rot, pos), req, res);
    if (res.isCollision()) {
        const fcl::Contactd &c = res.getContact(0);
        out->colliding = true;
        out->within = true;
        out->distance = 0;
        out->tri_a = c.b1;
        out->tri_b = c.b2;
    }
    return 0;
}

const char *fcl_ref_version(void)
{
    return FCL_VERSION;
}

} // extern "C"
