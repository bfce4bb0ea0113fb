//! The fixtures the core's tests share (`brittle_fixtures`), and its Python
//! scripts (`tests/support/`).

pub use brittle_fixtures::{bonded_squares, python_has, small_impact};

/// Run `tests/support/<script>` with `input` as JSON on stdin; its stdout,
/// parsed as JSON.
pub fn python_json<T: serde::de::DeserializeOwned>(script: &str, input: &serde_json::Value) -> T {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/support")
        .join(script);
    brittle_fixtures::python_json(&path, input)
}
