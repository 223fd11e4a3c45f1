//! Build script: with feature `cgal`, compiles the C++17 CGAL reference harness in
//! `reference_cpp/` (used only by tests, the `compare` binary and `src/reference.rs`; the library
//! itself has no C++ dependency). Without the feature it does nothing.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    #[cfg(feature = "cgal")]
    cgal::build();
}

#[cfg(feature = "cgal")]
mod cgal {
    use std::path::PathBuf;

    const SOURCES: [&str; 5] = [
        "common.cpp",
        "dt2.cpp",
        "dt3.cpp",
        "predicates.cpp",
        "mesh.cpp",
    ];
    const INSTALL: &str = "apt-get install libcgal-dev libgmp-dev libmpfr-dev";

    fn base() -> cc::Build {
        let mut b = cc::Build::new();
        b.cpp(true)
            .std("c++17")
            // CGAL's interval filters need the compiler to respect the rounding mode.
            .flag_if_supported("-frounding-math")
            .debug(false)
            .warnings(false)
            .include("reference_cpp");
        // CGAL is slow at -O0/-O1 and the tests build with opt-level 1: at least -O2.
        let opt = std::env::var("OPT_LEVEL").unwrap_or_default();
        b.opt_level(if opt == "3" { 3 } else { 2 });
        if std::env::var("PROFILE").as_deref() == Ok("release") {
            b.define("NDEBUG", None).define("CGAL_NDEBUG", None);
        }
        if let Ok(dir) = std::env::var("CGAL_INCLUDE_DIR") {
            b.include(dir);
        }
        b
    }

    /// Compiles a one-line probe including each needed header, so a missing package gives one
    /// clear error instead of pages of compiler output.
    fn probe() {
        let out = PathBuf::from(std::env::var("OUT_DIR").expect("OUT_DIR"));
        let src = out.join("delone_cgal_probe.cpp");
        std::fs::write(
            &src,
            "#include <CGAL/version.h>\n#include <CGAL/Delaunay_triangulation_2.h>\n\
             #include <boost/version.hpp>\n#include <gmp.h>\n#include <mpfr.h>\n\
             #if CGAL_VERSION_NR < 1050500000\n#error CGAL >= 5.5 needed\n#endif\n\
             int delone_cgal_probe() { return 0; }\n",
        )
        .expect("write probe");
        let mut b = base();
        b.cargo_metadata(false).file(&src);
        if let Err(e) = b.try_compile("delone_cgal_probe") {
            eprintln!(
                "error: feature `cgal` needs the CGAL (>= 5.5), GMP and MPFR development \
                 headers, which were not found: install them with `{INSTALL}` \
                 (or set CGAL_INCLUDE_DIR). Compiler said: {e}"
            );
            std::process::exit(1);
        }
    }

    pub fn build() {
        println!("cargo:rerun-if-changed=reference_cpp");
        println!("cargo:rerun-if-env-changed=CGAL_INCLUDE_DIR");
        probe();
        let mut b = base();
        for s in SOURCES {
            b.file(format!("reference_cpp/{s}"));
        }
        b.compile("delone_cgal");
        println!("cargo:rustc-link-lib=mpfr");
        println!("cargo:rustc-link-lib=gmp");
    }
}
