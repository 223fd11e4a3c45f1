//! The command-line interface (`delone …`). Each subcommand lives in its own file; this file
//! holds the argument definitions and the dispatch. Errors are one line on stderr and exit
//! status 2 (`bin/delone.rs`).

/// `println!` that does not panic when standard output is closed or full (a pipe to `head`,
/// `/dev/full`): evaluates to a `Result` whose error names the failed write, for the
/// command's one-line error.
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($arg)*)
            .map_err(|e| format!("cannot write to standard output: {e}"))
    }};
}

/// `eprintln!` that does not panic when standard error is closed or full; a note that cannot
/// be written is lost (there is nowhere left to say so).
#[macro_export]
#[doc(hidden)]
macro_rules! errln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr().lock(), $($arg)*);
    }};
}

use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;

pub mod check;
pub mod info;
pub mod plot;
pub mod preview;
pub mod reconstruct;
pub mod reconstruct_ism;
pub mod reconstruct_psm;
pub mod render;
pub mod slice;

/// What a subcommand returns: its exit status, or an error to print as one line.
pub type CliResult = Result<ExitCode, Box<dyn std::error::Error + Send + Sync>>;

#[derive(Parser, Debug)]
#[command(
    name = "delone",
    version,
    about = "Exact surface reconstruction from planar contours"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Reconstruct a closed surface from contours (without INPUT: a bundled sample).
    Reconstruct(ReconstructArgs),
    /// Describe a contour file: levels, contours, points, nesting, branching.
    Info(InfoArgs),
    /// Check a mesh: closed, 2-manifold, oriented, no self-intersection (exit 1 if not).
    Check(CheckArgs),
    /// Cut a mesh with parallel planes into an SLC contour file.
    Slice(SliceArgs),
    /// Draw one level (contours, Delone triangulation, skeletons) as SVG.
    Plot(PlotArgs),
    /// Render a mesh to PNG.
    Render(RenderArgs),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Method {
    /// Polyhedral surface method (parallel contours).
    Psm,
    /// Implicit surface method (contours on any planes).
    Ism,
    /// The PSM; where it cannot build a checked mesh from valid contours, or the contours are
    /// not on parallel planes, the ISM, said in a note (its surface passes near the contours,
    /// not exactly through them).
    Auto,
}

/// The ISM's linear solver (`ism::solve::Solver`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SolverArg {
    /// Dense up to 10k constraints, scalable beyond.
    Auto,
    /// The global interpolant by a dense LBLᵀ solve (at most 20k constraints).
    Dense,
    /// Partition of unity of local dense fits (any size).
    Scalable,
    /// The global interpolant by ferreus_rbf's FMM (cargo feature `ferreus`).
    Fmm,
}

#[derive(Args, Debug, Clone)]
pub struct ReconstructArgs {
    /// Input contours: .slc, .cnt, .contour or .dcm (RT Structure Set). Omit for the bundled
    /// sample.
    pub input: Option<PathBuf>,
    /// Output mesh: .ply, .obj, .stl, .off or .brep.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    #[arg(long, value_enum, default_value_t = Method::Psm)]
    pub method: Method,
    /// ROI name or number (RT Structure Sets).
    #[arg(long, allow_hyphen_values = true)]
    pub roi: Option<String>,
    /// RT Structure Sets: every ROI with closed contours, one mesh each, named
    /// `<OUT stem>_<ROI>.<OUT extension>` (default `<INPUT stem>_<ROI>.ply`; --stats and
    /// --preview likewise). ROIs without contours or with other contour types (POINT markers)
    /// are skipped with a note; one that fails is named and the others still run (exit status
    /// 2 if any failed).
    #[arg(long, conflicts_with = "roi")]
    pub all_rois: bool,
    /// Write run statistics as JSON.
    #[arg(long)]
    pub stats: Option<PathBuf>,
    /// PSM: 2DSS overlap threshold in (0, 0.5): a region whose overlap with every region of the
    /// adjacent level is below this fraction of the smaller one's area maps to nothing there
    /// and is capped, not joined. 0 turns the 2DSS off: any contour may join any. [default:
    /// 0.1]
    #[arg(long)]
    pub overlap_threshold: Option<f64>,
    /// PSM: no internal points (the EVS vertices of the neighbouring levels, thesis §5.3); the
    /// slabs then have the contours' points only. By default they are used, and dropped only
    /// when the result with them fails its checks (a note says so).
    #[arg(long)]
    pub no_internal_points: bool,
    /// ISM: polygoniser cell size (default: derived from the data's extent).
    #[arg(long)]
    pub cell: Option<f64>,
    /// ISM: linear solver. [default: auto]
    #[arg(long, value_enum)]
    pub solver: Option<SolverArg>,
    /// Render the result to this PNG after writing it.
    #[arg(long)]
    pub preview: Option<PathBuf>,
    /// Remove repeated consecutive points and the tips of zero-width spikes, where a contour
    /// folds back on itself, and split keyhole contours (a hole joined to its outer wall by a
    /// zero-width cut) into the wall and the hole (each change is reported; the regions are
    /// unchanged).
    #[arg(long)]
    pub fix_repeated: bool,
    /// No progress bar and no summary line (notes and errors are still printed).
    #[arg(short, long)]
    pub quiet: bool,
}

#[derive(Args, Debug)]
pub struct InfoArgs {
    pub input: PathBuf,
    #[arg(long, allow_hyphen_values = true)]
    pub roi: Option<String>,
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct CheckArgs {
    pub mesh: PathBuf,
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct SliceArgs {
    /// Mesh to slice (.obj, .off, .ply, .stl).
    pub mesh: PathBuf,
    /// Output .slc file.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Number of planes, evenly spaced strictly inside the mesh's extent along the axis.
    #[arg(long, default_value_t = 20)]
    pub planes: usize,
    /// Explicit plane positions along the axis, comma-separated (overrides --planes); may start
    /// with a minus sign.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub z: Vec<f64>,
    /// The axis the planes are normal to: z (planes z = const, written as SLC 0), or x or y
    /// (planes x = const or y = const, written as SLC 1 with 3D points, which `reconstruct`
    /// reads in the mesh's own frame).
    #[arg(long, default_value = "z", value_parser = ["x", "y", "z"])]
    pub axis: String,
}

#[derive(Args, Debug)]
pub struct PlotArgs {
    pub input: PathBuf,
    #[arg(long, default_value_t = 0)]
    pub level: usize,
    /// Also draw the mapping groups and projected Joint Voronoi Diagram of slab K (levels K, K+1).
    #[arg(long)]
    pub slab: Option<usize>,
    #[arg(long, allow_hyphen_values = true)]
    pub roi: Option<String>,
    #[arg(short, long)]
    pub output: PathBuf,
}

#[derive(Args, Debug)]
pub struct RenderArgs {
    pub mesh: PathBuf,
    #[arg(short, long)]
    pub output: PathBuf,
    #[arg(long, default_value_t = 3)]
    pub views: usize,
    #[arg(long, default_value_t = 1200)]
    pub width: u32,
    #[arg(long, default_value_t = 400)]
    pub height: u32,
}

/// Runs the parsed command.
pub fn run(cli: Cli) -> CliResult {
    match cli.command {
        Command::Reconstruct(a) => reconstruct::run(a),
        Command::Info(a) => info::run(a),
        Command::Check(a) => check::run(a),
        Command::Slice(a) => slice::run(a),
        Command::Plot(a) => plot::run(a),
        Command::Render(a) => render::run(a),
    }
}

/// A volume for the summary lines, with six significant digits; in mm³ and cm³ for an RT
/// Structure Set (whose coordinates are millimetres), in the input's units cubed otherwise.
pub(crate) fn volume_text(volume: f64, format: crate::io::read::Format) -> String {
    let six = |v: f64| {
        let digits = if v == 0.0 || !v.is_finite() {
            0
        } else {
            (5 - v.abs().log10().floor() as i32).clamp(0, 12) as usize
        };
        format!("{v:.digits$}")
    };
    match format {
        crate::io::read::Format::RtStruct => {
            format!("{} mm³ = {} cm³", six(volume), six(volume / 1000.0))
        }
        _ => six(volume),
    }
}
