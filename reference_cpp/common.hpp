// Shared helpers of the harness: error capture and output allocation.
#ifndef DELONE_CGAL_COMMON_HPP
#define DELONE_CGAL_COMMON_HPP

#include <cstdlib>
#include <cstring>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "delone_cgal.h"

namespace delone_cgal {

void set_error(const std::string& msg);

// Runs f, turning every exception into a non-zero return and a message.
template <class F>
int guarded(F&& f) {
    try {
        f();
        return 0;
    } catch (const std::exception& e) {
        set_error(e.what());
    } catch (...) {
        set_error("unknown C++ exception");
    }
    return 1;
}

// Copies v into a malloc'ed array (the caller frees it with delone_cgal_free).
template <class T>
T* to_malloc(const std::vector<T>& v) {
    if (v.empty()) return nullptr;
    T* p = static_cast<T*>(std::malloc(v.size() * sizeof(T)));
    if (p == nullptr) throw std::bad_alloc();
    std::memcpy(p, v.data(), v.size() * sizeof(T));
    return p;
}

}  // namespace delone_cgal

#endif
