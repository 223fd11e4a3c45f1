// The four predicates through CGAL's Epick kernel (filtered, exact fallback): a second exact
// oracle for src/predicates.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cstdint>

#include "common.hpp"

namespace {
typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_2 P2;
typedef K::Point_3 P3;

P2 p2(const double* c, size_t i) { return P2(c[2 * i], c[2 * i + 1]); }
P3 p3(const double* c, size_t i) { return P3(c[3 * i], c[3 * i + 1], c[3 * i + 2]); }
}  // namespace

extern "C" int delone_cgal_orientation_2(const double* cases, size_t ncases, int8_t* out) {
    return delone_cgal::guarded([&] {
        for (size_t k = 0; k < ncases; ++k) {
            const double* c = cases + 6 * k;
            out[k] = int8_t(CGAL::orientation(p2(c, 0), p2(c, 1), p2(c, 2)));
        }
    });
}

extern "C" int delone_cgal_side_of_oriented_circle(const double* cases, size_t ncases,
                                                   int8_t* out) {
    return delone_cgal::guarded([&] {
        for (size_t k = 0; k < ncases; ++k) {
            const double* c = cases + 8 * k;
            out[k] = int8_t(CGAL::side_of_oriented_circle(p2(c, 0), p2(c, 1), p2(c, 2), p2(c, 3)));
        }
    });
}

extern "C" int delone_cgal_orientation_3(const double* cases, size_t ncases, int8_t* out) {
    return delone_cgal::guarded([&] {
        for (size_t k = 0; k < ncases; ++k) {
            const double* c = cases + 12 * k;
            out[k] = int8_t(CGAL::orientation(p3(c, 0), p3(c, 1), p3(c, 2), p3(c, 3)));
        }
    });
}

extern "C" int delone_cgal_side_of_oriented_sphere(const double* cases, size_t ncases,
                                                   int8_t* out) {
    return delone_cgal::guarded([&] {
        for (size_t k = 0; k < ncases; ++k) {
            const double* c = cases + 15 * k;
            out[k] = int8_t(CGAL::side_of_oriented_sphere(p3(c, 0), p3(c, 1), p3(c, 2), p3(c, 3),
                                                          p3(c, 4)));
        }
    });
}
