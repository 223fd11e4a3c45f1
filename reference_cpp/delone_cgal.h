// extern "C" API of the CGAL reference harness (see src/reference.rs for the Rust side).
//
// Conventions: every function returns 0 on success and non-zero on failure, in which case
// delone_cgal_last_error() gives a message (thread-local). Output arrays are allocated with
// malloc by the callee and released by the caller with delone_cgal_free. Point arrays are flat
// (x0, y0, x1, y1, ...) or (x0, y0, z0, ...); index arrays are flat uint32 triples/quadruples.
#ifndef DELONE_CGAL_H
#define DELONE_CGAL_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

const char* delone_cgal_last_error(void);
void delone_cgal_free(void* p);

// 2D Delaunay, Delaunay_triangulation_2 over Epick.
// mode 0: range insertion of (point, index) pairs (CGAL spatially sorts them);
// mode 1: one-by-one insertion in a random order (seeded) into a Triangulation_hierarchy_2.
// Finite triangles as input-index triples, counter-clockwise. For duplicate input points only
// one index survives (which one is CGAL's choice in mode 0; the first inserted in mode 1).
int delone_cgal_dt2(const double* xy, size_t n, int mode, uint64_t seed, uint32_t** tris,
                    size_t* ntris);
// Same construction, returning only the number of finite faces (for timing).
int delone_cgal_dt2_count(const double* xy, size_t n, int mode, uint64_t seed, size_t* nfaces);

// 3D Delaunay, Delaunay_triangulation_3 over Epick, range insertion with indices; finite
// cells as index quadruples, positively oriented in CGAL's sense (orientation == POSITIVE).
int delone_cgal_dt3(const double* xyz, size_t n, uint32_t** tets, size_t* ntets);
int delone_cgal_dt3_count(const double* xyz, size_t n, size_t* ncells);

// Predicates through Epick, batched: `cases` holds ncases consecutive cases of 3/4 2D points
// or 4/5 3D points; out[i] is -1, 0 or 1 (CGAL's Orientation / Oriented_side values).
int delone_cgal_orientation_2(const double* cases, size_t ncases, int8_t* out);
int delone_cgal_side_of_oriented_circle(const double* cases, size_t ncases, int8_t* out);
int delone_cgal_orientation_3(const double* cases, size_t ncases, int8_t* out);
int delone_cgal_side_of_oriented_sphere(const double* cases, size_t ncases, int8_t* out);

// Properties of a triangle soup (vertices, triangles), see src/reference.rs MeshProperties.
// flags[0] soup is a polygon mesh (is_polygon_soup_a_polygon_mesh: manifold, consistently
//          oriented), flags[1] orientable 2-manifold (orient_polygon_soup succeeds on a copy
//          without duplicating vertices), flags[2] closed, flags[3] outward oriented,
//          flags[4] self-intersecting; -1 where not defined. volume: NaN where not defined.
int delone_cgal_mesh_properties(const double* xyz, size_t nv, const uint32_t* tris, size_t nt,
                                int8_t* flags, double* volume);

// Approximate symmetric Hausdorff distance between two triangle meshes (each must be a polygon
// mesh), sampling `samples` random points on the faces of each (plus vertices and edges).
int delone_cgal_hausdorff(const double* xyz1, size_t nv1, const uint32_t* tris1, size_t nt1,
                          const double* xyz2, size_t nv2, const uint32_t* tris2, size_t nt2,
                          size_t samples, uint32_t seed, double* out);

#ifdef __cplusplus
}
#endif

#endif
