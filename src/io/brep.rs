//! The thesis's B-Rep (boundary representation) file format (appendix "BRep File Grammar",
//! SPEC.md §6): reader, writer, and conversion from and to [`TriMesh`].
//!
//! A file holds shell sets, each holding shells. A shell lists `VERTICES n` points, `EDGES m`
//! half-edges as `(from, to)` pairs, three per face (face `f` is half-edges `3f, 3f+1, 3f+2`, a
//! closed loop), `FACES f` followed by one `k(p)` partner entry per half-edge, and `CONTOURS c`
//! boundary loops `(len) e0 e1 …`. The partner `p` of an interior half-edge is its twin
//! (reversed endpoints); on a boundary (an open shell) it is the next boundary half-edge along
//! the boundary loop, i.e. the one leaving `k`'s head. `#` starts a comment anywhere.
//!
//! The reader checks everything the grammar and these conventions imply: counts at least 1
//! where the grammar says `pos int n0`, `EDGES = 3 · FACES`, indices in range, face loops
//! closed, every `k` exactly once, twins symmetric, boundary partners forming loops, and the
//! `CONTOURS` being exactly those loops (in partner order, any rotation). It does not decide
//! whether the shell is a good surface: that is [`crate::mesh::check()`]'s job.
//!
//! Design choices: [`Brep::from_mesh`] writes one shell set with one shell (the whole mesh, in
//! its vertex and face order) so that write → read gives back the same `TriMesh`; its loops
//! start at their smallest half-edge index and are ordered by it. [`Brep::to_mesh`]
//! concatenates all shells.

use super::error::{ReadError, ReadErrorKind};
use crate::mesh::TriMesh;
use crate::mesh::halfedge::{EdgeKind, HalfEdges};
use crate::predicates::{EXACT_RANGE, Point3};
use std::io::{self, Write};

/// A B-Rep file: shell sets.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Brep {
    pub shell_sets: Vec<ShellSet>,
}

/// A set of shells.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ShellSet {
    pub shells: Vec<Shell>,
}

/// One shell: a triangulated surface with its half-edge partners and boundary loops.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Shell {
    pub vertices: Vec<Point3>,
    /// `(from, to)` of each half-edge; face `f` is half-edges `3f..3f+3`.
    pub half_edges: Vec<[u32; 2]>,
    /// The partner of each half-edge (twin, or next boundary half-edge).
    pub partners: Vec<u32>,
    /// Boundary loops as half-edge indices in partner order.
    pub contours: Vec<Vec<u32>>,
}

/// Why a mesh cannot be expressed as a B-Rep shell.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BrepError {
    #[error("B-Rep: a shell needs at least one vertex and one face")]
    Empty,
    #[error("B-Rep: face {face} has an index out of range or a repeated vertex")]
    BadFace { face: usize },
    #[error("B-Rep: edge {a}-{b} is not a manifold edge ({what}); partners are undefined")]
    NonManifoldEdge { a: u32, b: u32, what: &'static str },
    #[error(
        "B-Rep: vertex {vertex} has {count} boundary half-edges leaving it; the next boundary half-edge is ambiguous"
    )]
    AmbiguousBoundary { vertex: u32, count: usize },
}

impl Shell {
    /// The triangles of the shell.
    pub fn triangles(&self) -> Vec<[u32; 3]> {
        self.half_edges
            .chunks_exact(3)
            .map(|h| [h[0][0], h[1][0], h[2][0]])
            .collect()
    }

    /// The shell as a mesh.
    pub fn to_mesh(&self) -> TriMesh {
        TriMesh::new(self.vertices.clone(), self.triangles())
    }

    /// The shell of a mesh: half-edges in face order, partners and loops computed.
    pub fn from_mesh(m: &TriMesh) -> Result<Shell, BrepError> {
        if m.vertices.is_empty() || m.triangles.is_empty() {
            return Err(BrepError::Empty);
        }
        let nv = m.vertices.len();
        for (f, t) in m.triangles.iter().enumerate() {
            if t.iter().any(|&i| i as usize >= nv) || t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
                return Err(BrepError::BadFace { face: f });
            }
        }
        let he = HalfEdges::build(&m.triangles, &vec![true; m.triangles.len()]);
        let nh = 3 * m.triangles.len();
        let half_edges: Vec<[u32; 2]> = (0..nh)
            .map(|h| {
                let t = m.triangles[h / 3];
                [t[h % 3], t[(h % 3 + 1) % 3]]
            })
            .collect();
        // Boundary half-edges leaving each vertex.
        let mut leaving: Vec<Vec<u32>> = vec![Vec::new(); nv];
        for e in 0..he.edge_count() {
            let [a, b] = he.edge_ends(e).map(|v| v.0);
            match he.kind(e) {
                EdgeKind::Manifold => {}
                EdgeKind::Boundary => {
                    let h = he.edge_members(e)[0].0;
                    leaving[half_edges[h as usize][0] as usize].push(h);
                }
                EdgeKind::Inconsistent => {
                    return Err(BrepError::NonManifoldEdge {
                        a,
                        b,
                        what: "two faces traverse it in the same direction",
                    });
                }
                EdgeKind::NonManifold => {
                    return Err(BrepError::NonManifoldEdge {
                        a,
                        b,
                        what: "more than two faces",
                    });
                }
            }
        }
        let mut partners = vec![0u32; nh];
        for (h, p) in partners.iter_mut().enumerate() {
            let id = crate::mesh::HalfEdgeId(h as u32);
            if let Some(t) = he.twin(id) {
                *p = t.0;
            } else {
                let head = half_edges[h][1];
                let out = &leaving[head as usize];
                if out.len() != 1 {
                    return Err(BrepError::AmbiguousBoundary {
                        vertex: head,
                        count: out.len(),
                    });
                }
                *p = out[0];
            }
        }
        let mut shell = Shell {
            vertices: m.vertices.clone(),
            half_edges,
            partners,
            contours: Vec::new(),
        };
        shell.contours = shell.boundary_loops();
        Ok(shell)
    }

    /// Whether half-edge `k`'s partner is its twin (reversed endpoints).
    fn is_twin_entry(&self, k: usize) -> bool {
        let p = self.partners[k] as usize;
        self.half_edges[p] == [self.half_edges[k][1], self.half_edges[k][0]]
    }

    /// The cycles of the partner map on the boundary half-edges, each starting at its smallest
    /// index, ordered by it. Precondition: the partner map is valid.
    pub fn boundary_loops(&self) -> Vec<Vec<u32>> {
        let n = self.half_edges.len();
        let mut seen = vec![false; n];
        let mut loops = Vec::new();
        for s in 0..n {
            if seen[s] || self.is_twin_entry(s) {
                continue;
            }
            let mut l = Vec::new();
            let mut k = s;
            while !seen[k] {
                seen[k] = true;
                l.push(k as u32);
                k = self.partners[k] as usize;
            }
            loops.push(l);
        }
        loops
    }

    /// The contours rotated to start at their smallest index and sorted: equal for two shells
    /// with the same loops listed in any order and rotation.
    pub fn canonical_contours(&self) -> Vec<Vec<u32>> {
        let mut c: Vec<Vec<u32>> = self
            .contours
            .iter()
            .map(|l| {
                let i = l
                    .iter()
                    .enumerate()
                    .min_by_key(|(_, v)| **v)
                    .map_or(0, |(i, _)| i);
                let mut r = l.clone();
                r.rotate_left(i);
                r
            })
            .collect();
        c.sort();
        c
    }

    /// Same vertices, half-edges and partners, and the same loops up to order and rotation.
    pub fn equivalent(&self, o: &Shell) -> bool {
        self.vertices == o.vertices
            && self.half_edges == o.half_edges
            && self.partners == o.partners
            && self.canonical_contours() == o.canonical_contours()
    }

    /// Checks the partner conventions and the contours; the message names the defect.
    fn validate(&self) -> Result<(), String> {
        let nv = self.vertices.len() as u32;
        let nh = self.half_edges.len();
        for (k, h) in self.half_edges.iter().enumerate() {
            if h[0] >= nv || h[1] >= nv {
                return Err(format!("half-edge {k} has a vertex index out of range"));
            }
        }
        for f in 0..nh / 3 {
            let h = &self.half_edges[3 * f..3 * f + 3];
            if h[0][1] != h[1][0] || h[1][1] != h[2][0] || h[2][1] != h[0][0] {
                return Err(format!(
                    "face {f}: half-edges {}..{} do not form a closed loop",
                    3 * f,
                    3 * f + 2
                ));
            }
        }
        let mut target_of_boundary = vec![false; nh];
        for k in 0..nh {
            let p = self.partners[k] as usize;
            if self.is_twin_entry(k) {
                if self.partners[p] as usize != k {
                    return Err(format!(
                        "half-edge {k}: partner {p} is its twin but {p}'s partner is {}",
                        self.partners[p]
                    ));
                }
            } else {
                if self.half_edges[p][0] != self.half_edges[k][1] {
                    return Err(format!(
                        "half-edge {k}: partner {p} is neither its twin nor the boundary half-edge leaving its head"
                    ));
                }
                if self.is_twin_entry(p) {
                    return Err(format!(
                        "half-edge {k}: boundary partner {p} is an interior half-edge"
                    ));
                }
                if std::mem::replace(&mut target_of_boundary[p], true) {
                    return Err(format!("half-edge {p} follows two boundary half-edges"));
                }
            }
        }
        let mut in_contour = vec![false; nh];
        for (c, l) in self.contours.iter().enumerate() {
            for (i, &k) in l.iter().enumerate() {
                let k = k as usize;
                if k >= nh || self.is_twin_entry(k) {
                    return Err(format!(
                        "contour {c}: entry {k} is not a boundary half-edge"
                    ));
                }
                if std::mem::replace(&mut in_contour[k], true) {
                    return Err(format!("contour {c}: half-edge {k} is listed twice"));
                }
                let next = l[(i + 1) % l.len()];
                if self.partners[k] != next {
                    return Err(format!(
                        "contour {c}: half-edge {k} is followed by {next}, but its partner is {}",
                        self.partners[k]
                    ));
                }
            }
        }
        if let Some(k) = (0..nh).find(|&k| !self.is_twin_entry(k) && !in_contour[k]) {
            return Err(format!("boundary half-edge {k} belongs to no contour"));
        }
        Ok(())
    }
}

impl Brep {
    /// One shell set with one shell holding the whole mesh.
    pub fn from_mesh(m: &TriMesh) -> Result<Brep, BrepError> {
        Ok(Brep {
            shell_sets: vec![ShellSet {
                shells: vec![Shell::from_mesh(m)?],
            }],
        })
    }

    /// All shells concatenated into one mesh.
    pub fn to_mesh(&self) -> TriMesh {
        let mut m = TriMesh::default();
        for s in self.shell_sets.iter().flat_map(|s| &s.shells) {
            m.append(&s.to_mesh());
        }
        m
    }

    /// Same shell sets with equivalent shells ([`Shell::equivalent`]).
    pub fn equivalent(&self, o: &Brep) -> bool {
        self.shell_sets.len() == o.shell_sets.len()
            && self.shell_sets.iter().zip(&o.shell_sets).all(|(a, b)| {
                a.shells.len() == b.shells.len()
                    && a.shells.iter().zip(&b.shells).all(|(x, y)| x.equivalent(y))
            })
    }
}

/// Writes a B-Rep file (one value or entry per line, comments naming the parts).
pub fn write_brep<W: Write>(w: &mut W, b: &Brep) -> io::Result<()> {
    writeln!(
        w,
        "NUM_SHELL_SETS {} # written by delone",
        b.shell_sets.len()
    )?;
    for set in &b.shell_sets {
        writeln!(w, "BEGIN_SHELL_SET")?;
        writeln!(w, "NUM_SHELLS {}", set.shells.len())?;
        for s in &set.shells {
            writeln!(w, "BEGIN_SHELL")?;
            writeln!(w, "VERTICES {}", s.vertices.len())?;
            for p in &s.vertices {
                writeln!(w, "{:?} {:?} {:?}", p.x, p.y, p.z)?;
            }
            writeln!(w, "EDGES {}", s.half_edges.len())?;
            for h in &s.half_edges {
                writeln!(w, "{} {}", h[0], h[1])?;
            }
            writeln!(w, "FACES {}", s.half_edges.len() / 3)?;
            for (k, p) in s.partners.iter().enumerate() {
                writeln!(w, "{k}({p})")?;
            }
            writeln!(w, "CONTOURS {}", s.contours.len())?;
            for l in &s.contours {
                write!(w, "({})", l.len())?;
                for e in l {
                    write!(w, " {e}")?;
                }
                writeln!(w)?;
            }
            writeln!(w, "END_SHELL")?;
        }
        writeln!(w, "END_SHELL_SET")?;
    }
    Ok(())
}

/// Tokens with their line numbers, comments removed.
struct Tokens<'a> {
    toks: Vec<(usize, &'a str)>,
    pos: usize,
    len: usize,
}

impl<'a> Tokens<'a> {
    fn new(s: &'a str) -> Self {
        let toks: Vec<(usize, &str)> = s
            .lines()
            .enumerate()
            .flat_map(|(i, l)| {
                l.split('#')
                    .next()
                    .unwrap_or("")
                    .split_whitespace()
                    .map(move |t| (i + 1, t))
            })
            .collect();
        Tokens {
            toks,
            pos: 0,
            len: s.len(),
        }
    }
    fn line(&self) -> usize {
        self.toks
            .get(self.pos)
            .or(self.toks.last())
            .map_or(1, |t| t.0)
    }
    fn next(&mut self, expected: &str) -> Result<(usize, &'a str), ReadError> {
        let t = self.toks.get(self.pos).copied().ok_or_else(|| {
            ReadError::new(ReadErrorKind::UnexpectedEof {
                expected: expected.to_string(),
            })
        })?;
        self.pos += 1;
        Ok(t)
    }
    fn keyword(&mut self, kw: &str) -> Result<(), ReadError> {
        let (l, t) = self.next(kw)?;
        if t != kw {
            return Err(ReadError::new(ReadErrorKind::Syntax(format!(
                "expected {kw}, found {t:?}"
            )))
            .at_line(l));
        }
        Ok(())
    }
    /// `pos integer` (`+? digit+`); with `nonzero`, `pos int n0`.
    fn integer(&mut self, what: &str, nonzero: bool) -> Result<(usize, u64), ReadError> {
        let (l, t) = self.next(what)?;
        Ok((l, parse_int(t, nonzero, l)?))
    }
    /// A declared count, refused when the file cannot hold that many items.
    fn count(&mut self, what: &str, nonzero: bool) -> Result<(usize, u64), ReadError> {
        let (l, n) = self.integer(what, nonzero)?;
        let limit = (self.len as u64).min(u32::MAX as u64);
        if n > limit {
            return Err(ReadError::new(ReadErrorKind::CountTooLarge {
                what: what.to_string(),
                count: n,
                limit,
            })
            .at_line(l));
        }
        Ok((l, n))
    }
}

fn parse_int(t: &str, nonzero: bool, l: usize) -> Result<u64, ReadError> {
    let digits = t.strip_prefix('+').unwrap_or(t);
    let bad = || {
        ReadError::new(ReadErrorKind::BadNumber {
            token: t.to_string(),
        })
        .at_line(l)
    };
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return Err(bad());
    }
    let v: u64 = digits.parse().map_err(|_| bad())?;
    if nonzero && v == 0 {
        return Err(ReadError::new(ReadErrorKind::Syntax(
            "a count here must be at least 1".into(),
        ))
        .at_line(l));
    }
    Ok(v)
}

/// `float number` of the grammar: sign, digits, optional fraction and exponent (no inf/nan).
fn parse_float(t: &str, l: usize) -> Result<f64, ReadError> {
    let ok = t.bytes().any(|b| b.is_ascii_digit())
        && t.bytes()
            .all(|b| b.is_ascii_digit() || matches!(b, b'+' | b'-' | b'.' | b'e' | b'E'));
    if !ok {
        return Err(ReadError::new(ReadErrorKind::BadNumber {
            token: t.to_string(),
        })
        .at_line(l));
    }
    // Not a number, or a non-zero decimal that would be read as 0: refused by name.
    let v = super::read::parse_f64(t).map_err(|k| ReadError::new(k).at_line(l))?;
    if !v.is_finite() {
        return Err(ReadError::new(ReadErrorKind::NonFinite { value: v }).at_line(l));
    }
    if !EXACT_RANGE.contains(v) {
        return Err(ReadError::new(ReadErrorKind::OutOfRange { value: v }).at_line(l));
    }
    Ok(v)
}

/// Parses a B-Rep file.
pub fn parse_brep(s: &str) -> Result<Brep, ReadError> {
    let mut t = Tokens::new(s);
    t.keyword("NUM_SHELL_SETS")?;
    let (_, nsets) = t.count("NUM_SHELL_SETS", true)?;
    let mut b = Brep::default();
    for _ in 0..nsets {
        t.keyword("BEGIN_SHELL_SET")?;
        t.keyword("NUM_SHELLS")?;
        let (_, nshells) = t.count("NUM_SHELLS", true)?;
        let mut set = ShellSet::default();
        for _ in 0..nshells {
            set.shells.push(parse_shell(&mut t)?);
        }
        t.keyword("END_SHELL_SET")?;
        b.shell_sets.push(set);
    }
    if let Some(&(l, tok)) = t.toks.get(t.pos) {
        return Err(ReadError::new(ReadErrorKind::Syntax(format!(
            "unexpected {tok:?} after the last shell set"
        )))
        .at_line(l));
    }
    Ok(b)
}

fn parse_shell(t: &mut Tokens<'_>) -> Result<Shell, ReadError> {
    t.keyword("BEGIN_SHELL")?;
    let shell_line = t.line();
    t.keyword("VERTICES")?;
    let (_, nv) = t.count("VERTICES", true)?;
    let mut s = Shell {
        vertices: Vec::with_capacity(nv as usize),
        ..Shell::default()
    };
    for _ in 0..nv {
        let mut c = [0.0; 3];
        for v in &mut c {
            let (l, tok) = t.next("a vertex coordinate")?;
            *v = parse_float(tok, l)?;
        }
        s.vertices.push(Point3::new(c[0], c[1], c[2]));
    }
    t.keyword("EDGES")?;
    let (el, ne) = t.count("EDGES", true)?;
    s.half_edges.reserve(ne as usize);
    for _ in 0..ne {
        let (_, a) = t.integer("a half-edge's start vertex", false)?;
        let (l, b) = t.integer("a half-edge's end vertex", false)?;
        if a >= nv || b >= nv {
            return Err(ReadError::new(ReadErrorKind::Syntax(format!(
                "half-edge ({a}, {b}): vertex index out of range (VERTICES {nv})"
            )))
            .at_line(l));
        }
        s.half_edges.push([a as u32, b as u32]);
    }
    t.keyword("FACES")?;
    let (fl, nf) = t.count("FACES", true)?;
    if ne != 3 * nf {
        return Err(ReadError::new(ReadErrorKind::CountMismatch {
            what: "EDGES (3 per face)".into(),
            declared: ne,
            found: 3 * nf,
        })
        .at_line(el.max(fl)));
    }
    let mut partners = vec![u32::MAX; ne as usize];
    for _ in 0..ne {
        let (l, tok) = t.next("a FACES entry k(p)")?;
        let bad = || {
            ReadError::new(ReadErrorKind::Syntax(format!(
                "expected a partner entry k(p), found {tok:?}"
            )))
            .at_line(l)
        };
        let (k, rest) = tok.split_once('(').ok_or_else(bad)?;
        let p = rest.strip_suffix(')').ok_or_else(bad)?;
        let k = parse_int(k, false, l)?;
        let p = parse_int(p, false, l)?;
        if k >= ne || p >= ne {
            return Err(ReadError::new(ReadErrorKind::Syntax(format!(
                "partner entry {k}({p}): half-edge index out of range (EDGES {ne})"
            )))
            .at_line(l));
        }
        if partners[k as usize] != u32::MAX {
            return Err(ReadError::new(ReadErrorKind::Syntax(format!(
                "half-edge {k} has two partner entries"
            )))
            .at_line(l));
        }
        partners[k as usize] = p as u32;
    }
    s.partners = partners;
    t.keyword("CONTOURS")?;
    let (_, nc) = t.count("CONTOURS", false)?;
    for _ in 0..nc {
        let (l, tok) = t.next("a contour length (n)")?;
        let len = tok
            .strip_prefix('(')
            .and_then(|r| r.strip_suffix(')'))
            .ok_or_else(|| {
                ReadError::new(ReadErrorKind::Syntax(format!(
                    "expected a contour length (n), found {tok:?}"
                )))
                .at_line(l)
            })?;
        let len = parse_int(len, true, l)?;
        if len > ne {
            return Err(ReadError::new(ReadErrorKind::CountTooLarge {
                what: "contour length".into(),
                count: len,
                limit: ne,
            })
            .at_line(l));
        }
        let mut c = Vec::with_capacity(len as usize);
        for _ in 0..len {
            let (el, e) = t.integer("a contour's half-edge", false)?;
            if e >= ne {
                return Err(ReadError::new(ReadErrorKind::Syntax(format!(
                    "contour entry {e}: half-edge index out of range (EDGES {ne})"
                )))
                .at_line(el));
            }
            c.push(e as u32);
        }
        s.contours.push(c);
    }
    let end_line = t.line();
    t.keyword("END_SHELL")?;
    s.validate().map_err(|m| {
        ReadError::new(ReadErrorKind::Syntax(format!(
            "shell starting at line {shell_line}: {m}"
        )))
        .at_line(end_line)
    })?;
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TET: &str = "NUM_SHELL_SETS 1 BEGIN_SHELL_SET NUM_SHELLS 1 BEGIN_SHELL
VERTICES 4 0 0 0 1 0 0 0 1 0 0 0 1
EDGES 12 0 2 2 1 1 0 0 1 1 3 3 0 1 2 2 3 3 1 0 3 3 2 2 0
FACES 4 0(11) 1(6) 2(3) 3(2) 4(8) 5(9) 6(1) 7(10) 8(4) 9(5) 10(7) 11(0)
CONTOURS 0 END_SHELL END_SHELL_SET";

    #[test]
    fn tetrahedron_reads_and_matches_from_mesh() {
        let b = parse_brep(TET).unwrap();
        let s = &b.shell_sets[0].shells[0];
        let again = Shell::from_mesh(&s.to_mesh()).unwrap();
        assert_eq!(&again, s);
    }

    #[test]
    fn wrong_partner_is_refused() {
        let bad = TET.replace("0(11)", "0(10)");
        let e = parse_brep(&bad).unwrap_err();
        assert!(matches!(e.kind, ReadErrorKind::Syntax(_)), "{e}");
    }

    #[test]
    fn zero_count_and_garbage_are_refused() {
        assert!(parse_brep("NUM_SHELL_SETS 0").is_err());
        let e = parse_brep(&TET.replace("VERTICES 4", "VERTICES 99999999999")).unwrap_err();
        assert!(matches!(e.kind, ReadErrorKind::CountTooLarge { .. }), "{e}");
        let e = parse_brep(&TET.replace("0 0 0 1 0 0", "0 0 nan 1 0 0")).unwrap_err();
        assert!(matches!(e.kind, ReadErrorKind::BadNumber { .. }), "{e}");
        assert_eq!(e.line, Some(2));
    }
}
