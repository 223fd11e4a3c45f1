// 3D Delaunay triangulations by CGAL (Delaunay_triangulation_3 over Epick).
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include "common.hpp"

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_3 Point;
typedef CGAL::Triangulation_vertex_base_with_info_3<uint32_t, K> Vb;
typedef CGAL::Delaunay_triangulation_cell_base_3<K> Cb;
typedef CGAL::Triangulation_data_structure_3<Vb, Cb> Tds;
typedef CGAL::Delaunay_triangulation_3<K, Tds> Dt;

void build(const double* xyz, size_t n, Dt& dt) {
    if (n > UINT32_MAX) throw std::length_error("more than 2^32 points");
    std::vector<std::pair<Point, uint32_t>> pts;
    pts.reserve(n);
    for (size_t i = 0; i < n; ++i)
        pts.emplace_back(Point(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]), uint32_t(i));
    dt.insert(pts.begin(), pts.end());
}

}  // namespace

extern "C" int delone_cgal_dt3(const double* xyz, size_t n, uint32_t** tets, size_t* ntets) {
    return delone_cgal::guarded([&] {
        Dt dt;
        build(xyz, n, dt);
        std::vector<uint32_t> out;
        if (dt.dimension() == 3) {
            out.reserve(4 * dt.number_of_finite_cells());
            for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c)
                for (int i = 0; i < 4; ++i) out.push_back(c->vertex(i)->info());
        }
        *ntets = out.size() / 4;
        *tets = delone_cgal::to_malloc(out);
    });
}

extern "C" int delone_cgal_dt3_count(const double* xyz, size_t n, size_t* ncells) {
    return delone_cgal::guarded([&] {
        Dt dt;
        build(xyz, n, dt);
        *ncells = dt.dimension() == 3 ? dt.number_of_finite_cells() : 0;
    });
}
