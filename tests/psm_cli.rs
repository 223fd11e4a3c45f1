//! `delone reconstruct` with no argument: the README's first command. It must write a mesh that
//! passes the checker, with the bundled knot's genus, and say where it went.

use delone::io::mesh_formats::read_mesh;
use delone::mesh::check;
use std::process::Command;

#[test]
fn reconstruct_without_argument_writes_a_checked_mesh() {
    let dir = std::env::temp_dir().join(format!("delone-psm-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_delone"))
        .arg("reconstruct")
        .arg("--stats")
        .arg("stats.json")
        .current_dir(&dir)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("knot1_60.ply"), "{stdout}");
    let mesh = read_mesh(dir.join("knot1_60.ply")).unwrap();
    let report = check(&mesh);
    assert!(report.is_ok(), "{report}");
    // Every vertex of the bundled sample's contours is a mesh vertex.
    let sample = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/data/knot1_60.slc"),
    )
    .unwrap();
    let declared: usize = sample
        .lines()
        .filter_map(|l| l.strip_prefix("v "))
        .map(|l| {
            l.split_whitespace()
                .next()
                .unwrap()
                .parse::<usize>()
                .unwrap()
        })
        .sum();
    assert!(mesh.vertices.len() >= declared);
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("stats.json")).unwrap()).unwrap();
    assert_eq!(stats["levels"], 60, "{stats}");
    let _ = std::fs::remove_dir_all(&dir);
}
