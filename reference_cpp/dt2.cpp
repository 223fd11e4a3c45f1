// 2D Delaunay triangulations by CGAL (Delaunay_triangulation_2 over Epick).
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_hierarchy_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "common.hpp"

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_2 Point;

typedef CGAL::Triangulation_vertex_base_with_info_2<uint32_t, K> Vb;
typedef CGAL::Triangulation_data_structure_2<Vb> Tds;
typedef CGAL::Delaunay_triangulation_2<K, Tds> Dt;

typedef CGAL::Triangulation_vertex_base_with_info_2<uint32_t, K> Vbi;
typedef CGAL::Triangulation_hierarchy_vertex_base_2<Vbi> Vbh;
typedef CGAL::Triangulation_data_structure_2<Vbh> Tdsh;
typedef CGAL::Delaunay_triangulation_2<K, Tdsh> Dth;
typedef CGAL::Triangulation_hierarchy_2<Dth> Hierarchy;

void check_n(size_t n) {
    if (n > UINT32_MAX) throw std::length_error("more than 2^32 points");
}

template <class T>
void collect(const T& t, std::vector<uint32_t>& out) {
    out.reserve(3 * t.number_of_faces());
    for (auto f = t.finite_faces_begin(); f != t.finite_faces_end(); ++f) {
        for (int i = 0; i < 3; ++i) out.push_back(f->vertex(i)->info());
    }
}

void build_range(const double* xy, size_t n, Dt& dt) {
    std::vector<std::pair<Point, uint32_t>> pts;
    pts.reserve(n);
    for (size_t i = 0; i < n; ++i) pts.emplace_back(Point(xy[2 * i], xy[2 * i + 1]), uint32_t(i));
    dt.insert(pts.begin(), pts.end());
}

void build_hierarchy(const double* xy, size_t n, uint64_t seed, Hierarchy& h) {
    std::vector<uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    std::mt19937_64 rng(seed);
    std::shuffle(order.begin(), order.end(), rng);
    for (uint32_t i : order) {
        size_t before = h.number_of_vertices();
        Hierarchy::Vertex_handle v = h.insert(Point(xy[2 * i], xy[2 * i + 1]));
        if (h.number_of_vertices() != before) v->info() = i;
    }
}

}  // namespace

extern "C" int delone_cgal_dt2(const double* xy, size_t n, int mode, uint64_t seed,
                               uint32_t** tris, size_t* ntris) {
    return delone_cgal::guarded([&] {
        check_n(n);
        std::vector<uint32_t> out;
        if (mode == 0) {
            Dt dt;
            build_range(xy, n, dt);
            collect(dt, out);
        } else if (mode == 1) {
            Hierarchy h;
            build_hierarchy(xy, n, seed, h);
            collect(h, out);
        } else {
            throw std::invalid_argument("dt2: mode must be 0 (range) or 1 (hierarchy)");
        }
        *ntris = out.size() / 3;
        *tris = delone_cgal::to_malloc(out);
    });
}

extern "C" int delone_cgal_dt2_count(const double* xy, size_t n, int mode, uint64_t seed,
                                     size_t* nfaces) {
    return delone_cgal::guarded([&] {
        check_n(n);
        if (mode == 0) {
            Dt dt;
            build_range(xy, n, dt);
            *nfaces = dt.number_of_faces();
        } else if (mode == 1) {
            Hierarchy h;
            build_hierarchy(xy, n, seed, h);
            *nfaces = h.number_of_faces();
        } else {
            throw std::invalid_argument("dt2: mode must be 0 (range) or 1 (hierarchy)");
        }
    });
}
