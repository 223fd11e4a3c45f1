// Triangle-mesh properties by CGAL's Polygon_mesh_processing, as the reference for
// delone::mesh::check.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "common.hpp"

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_3 Point;
typedef CGAL::Surface_mesh<Point> Mesh;
typedef std::vector<std::size_t> Polygon;
namespace PMP = CGAL::Polygon_mesh_processing;

struct Soup {
    std::vector<Point> points;
    std::vector<Polygon> polygons;
    bool degenerate_face = false;  // a triangle with a repeated vertex index
};

Soup make_soup(const double* xyz, size_t nv, const uint32_t* tris, size_t nt) {
    Soup s;
    s.points.reserve(nv);
    for (size_t i = 0; i < nv; ++i) s.points.emplace_back(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    s.polygons.reserve(nt);
    for (size_t t = 0; t < nt; ++t) {
        Polygon p(3);
        for (int k = 0; k < 3; ++k) {
            uint32_t v = tris[3 * t + k];
            if (v >= nv)
                throw std::out_of_range("triangle " + std::to_string(t) + " has vertex index " +
                                        std::to_string(v) + " >= " + std::to_string(nv));
            p[k] = v;
        }
        if (p[0] == p[1] || p[1] == p[2] || p[0] == p[2]) s.degenerate_face = true;
        s.polygons.push_back(p);
    }
    return s;
}

Mesh to_mesh(const Soup& s) {
    Mesh m;
    PMP::polygon_soup_to_polygon_mesh(s.points, s.polygons, m);
    return m;
}

}  // namespace

extern "C" int delone_cgal_mesh_properties(const double* xyz, size_t nv, const uint32_t* tris,
                                           size_t nt, int8_t* flags, double* volume) {
    return delone_cgal::guarded([&] {
        for (int i = 0; i < 5; ++i) flags[i] = -1;
        *volume = std::numeric_limits<double>::quiet_NaN();
        Soup s = make_soup(xyz, nv, tris, nt);
        if (nt == 0 || s.degenerate_face) {
            flags[0] = 0;
            flags[1] = 0;
            return;
        }
        bool is_mesh = PMP::is_polygon_soup_a_polygon_mesh(s.polygons);
        flags[0] = is_mesh;
        Soup oriented = s;
        bool orientable = PMP::orient_polygon_soup(oriented.points, oriented.polygons);
        flags[1] = orientable;
        if (!orientable) return;
        Mesh om = to_mesh(oriented);
        bool closed = CGAL::is_closed(om);
        flags[2] = closed;
        flags[4] = PMP::does_self_intersect(om);
        if (is_mesh && closed) {
            Mesh m = to_mesh(s);
            flags[3] = PMP::is_outward_oriented(m);
            *volume = PMP::volume(m);
        }
    });
}

extern "C" int delone_cgal_hausdorff(const double* xyz1, size_t nv1, const uint32_t* tris1,
                                     size_t nt1, const double* xyz2, size_t nv2,
                                     const uint32_t* tris2, size_t nt2, size_t samples,
                                     uint32_t seed, double* out) {
    return delone_cgal::guarded([&] {
        Soup s1 = make_soup(xyz1, nv1, tris1, nt1);
        Soup s2 = make_soup(xyz2, nv2, tris2, nt2);
        if (nt1 == 0 || nt2 == 0) throw std::invalid_argument("hausdorff: empty mesh");
        if (s1.degenerate_face || !PMP::is_polygon_soup_a_polygon_mesh(s1.polygons))
            throw std::invalid_argument("hausdorff: first mesh is not a polygon mesh");
        if (s2.degenerate_face || !PMP::is_polygon_soup_a_polygon_mesh(s2.polygons))
            throw std::invalid_argument("hausdorff: second mesh is not a polygon mesh");
        Mesh m1 = to_mesh(s1);
        Mesh m2 = to_mesh(s2);
        auto np1 = PMP::parameters::number_of_points_on_faces(samples)
                       .use_random_uniform_sampling(true)
                       .random_seed(seed);
        auto np2 = PMP::parameters::number_of_points_on_faces(samples)
                       .use_random_uniform_sampling(true)
                       .random_seed(seed + 1);
        *out = PMP::approximate_symmetric_Hausdorff_distance<CGAL::Sequential_tag>(m1, m2, np1,
                                                                                   np2);
    });
}
