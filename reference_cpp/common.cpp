// Error capture and memory release of the harness.
#include "common.hpp"

namespace {
thread_local std::string last_error;
}

namespace delone_cgal {
void set_error(const std::string& msg) { last_error = msg; }
}  // namespace delone_cgal

extern "C" const char* delone_cgal_last_error(void) { return last_error.c_str(); }

extern "C" void delone_cgal_free(void* p) { std::free(p); }
