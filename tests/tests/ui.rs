//! trybuild ui tests: one file per macro error under `tests/ui/`, each with its `.stderr`.
//!
//! trybuild compiles the files in a project at `<target>/tests/trybuild/ftofc-tests/`, which
//! is the `CARGO_MANIFEST_DIR` the macro resolves `spec = "..."` against. This harness copies
//! the spec files the cases name (and writes a deliberately broken one) there first.

use std::fs;
use std::path::{Path, PathBuf};

fn target_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    exe.ancestors()
        .find(|d| d.join("CACHEDIR.TAG").is_file())
        .map(Path::to_path_buf)
        .or_else(|| exe.ancestors().nth(3).map(Path::to_path_buf))
        .expect("target directory")
}

fn place(project: &Path, rel: &str, text: &str) {
    let path = project.join(rel);
    fs::create_dir_all(path.parent().unwrap()).unwrap();
    fs::write(path, text).unwrap();
}

#[test]
fn ui() {
    let project = target_dir().join("tests/trybuild/ftofc-tests");
    let specs = Path::new(env!("CARGO_MANIFEST_DIR")).join("../specs");
    for rel in ["example1.toml", "paper/example1-printed.toml"] {
        let text = fs::read_to_string(specs.join(rel)).unwrap();
        place(&project, &format!("specs/{rel}"), &text);
    }
    place(
        &project,
        "specs/ui/broken.toml",
        "name = \"broken\"\np = 2\nm = 0\ndt = 1e-4\n\n[controller]\nT = 5.0\na = [1.0]\nk2 = 2.0\ntheta = 25.0\n",
    );
    // A valid design except for phi = 1e-39, whose 1/phi = 1e39 would overflow f32.
    place(
        &project,
        "specs/ui/tiny-phi.toml",
        "name = \"tiny-phi\"\np = 2\ndt = 1e-4\n\n[observer]\nT = 5.0\npoles = [-2.0, -3.0, -4.0]\n\n[controller]\nT = 5.0\na = [1.0]\nk2 = 2.0\ntheta = 25.0\nphi = 1e-39\n",
    );
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
}
