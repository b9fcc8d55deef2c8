//! `POST /api/evaluate`: a config's text (with the page's edits) to the numbers of
//! `peristome surface --json` and `peristome capture --json`, computed by the same library
//! functions and serialised by the same structs, plus a mesh and the controls for the page.

use std::collections::BTreeMap;
use std::sync::Mutex;
use std::time::Instant;

use peristome_runtime::{Surface, SurfaceKernels};
use serde::{Deserialize, Serialize};

use super::edit::{apply_edits, Edit};
use crate::loaded::Loaded;
use crate::mesh::{outcome_code, Mesh};
use crate::models::ModelInfo;
use crate::study::capture::{capture, CaptureOptions, SeedRow, Seeding, Summary};
use crate::study::control::{Stopped, Watch};
use crate::study::surface::{surface_numbers, SurfaceNumbers};

/// The request body.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvaluateRequest {
    /// The config's TOML text.
    pub config: String,
    /// Seed spacing of the capture (as `capture --delta`).
    #[serde(default = "default_delta")]
    pub delta: f64,
    /// Friction of the stable set; absent: the config's `[dynamics] friction`.
    #[serde(default)]
    pub mu: Option<f64>,
    /// Also run the capture.
    #[serde(default)]
    pub capture: bool,
    /// Also send a mesh of both halves (for the page).
    #[serde(default)]
    pub mesh: bool,
    /// The mesh's points along s and around theta per half.
    #[serde(default = "default_grid")]
    pub grid: [usize; 2],
    /// Edits applied to `config` first; the answer then carries the edited text.
    #[serde(default)]
    pub edits: Vec<Edit>,
}

fn default_delta() -> f64 {
    0.05
}

fn default_grid() -> [usize; 2] {
    [61, 21]
}

/// The answer: `surface --json`'s numbers (flattened: `measures`, `area`, `area_error`, `mu`,
/// `stable_area`, `stable_fraction`), `capture --json`'s summary as `capture`, and what the
/// page draws.
#[derive(Debug, Serialize)]
pub struct Evaluation {
    /// The edited text, when the request had edits.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub config: Option<String>,
    pub name: String,
    pub model: String,
    #[serde(flatten)]
    pub numbers: SurfaceNumbers,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub capture: Option<Summary>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mesh: Option<MeshView>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seeds: Option<SeedView>,
    pub controls: Controls,
    pub warnings: Vec<String>,
    /// Wall time of the surface numbers and mesh, and of the capture.
    pub surface_ms: f64,
    pub capture_ms: f64,
}

/// A mesh of both halves as flat arrays (WebGL buffers), with per-vertex fields.
#[derive(Debug, Serialize)]
pub struct MeshView {
    pub n_s: usize,
    pub n_theta: usize,
    /// x, y, z of each vertex, right half first.
    pub positions: Vec<f32>,
    /// Three vertex indices per triangle.
    pub faces: Vec<u32>,
    /// z of each vertex.
    pub height: Vec<f32>,
    /// F/N; null where it is not finite (a horizontal normal).
    pub friction_ratio: Vec<Option<f32>>,
    /// 1 where F/N < mu.
    pub stable: Vec<u8>,
    /// With a capture: the outcome code (in 0, out 1, retained 2, failed 3) of the seed
    /// nearest in (s, theta) to each vertex.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub outcome: Option<Vec<u8>>,
}

/// The capture's seeds on the right half, with their outcome codes (the outcome map).
#[derive(Debug, Serialize)]
pub struct SeedView {
    pub positions: Vec<f32>,
    pub outcome: Vec<u8>,
}

/// What the page offers a control for, read from the parsed config and its model.
#[derive(Debug, Serialize)]
pub struct Controls {
    pub declares: ModelInfo,
    pub knots: Vec<f64>,
    pub tables: BTreeMap<String, Vec<f64>>,
    pub tilt: f64,
    pub flaring_scale: f64,
    /// The ellipse's semi-axes (absent for other base curves).
    pub base_curve: BTreeMap<String, f64>,
    pub ribs: Option<RibControls>,
    pub constants: BTreeMap<String, f64>,
    pub friction: f64,
}

#[derive(Debug, Serialize)]
pub struct RibControls {
    pub height: f64,
    pub wavenumber: f64,
    pub sharpness: u32,
}

/// Why an evaluation gave no answer.
#[derive(Debug)]
pub enum EvaluateError {
    /// The request itself is wrong (its JSON, an edit, a number out of range).
    Request(String),
    /// The config does not load or validate: the CLI's message, and the edited text.
    Config {
        message: String,
        config: Option<String>,
    },
    /// A newer request stopped this one.
    Superseded,
}

/// Parses and evaluates a request body; `file` names the config in messages and summaries.
pub fn evaluate_body(
    body: &[u8],
    file: &str,
    watch: &dyn Watch,
    reuse: &Reuse,
) -> Result<Evaluation, EvaluateError> {
    let request: EvaluateRequest = serde_json::from_slice(body).map_err(|e| {
        EvaluateError::Request(format!(
            "the body is not an evaluate request ({{\"config\": \"<TOML>\", \"delta\": 0.05, \
             \"mu\": 0.5, \"capture\": true}}): {e}"
        ))
    })?;
    evaluate(&request, file, watch, reuse)
}

/// The surface numbers and mesh of the last evaluation, kept for the next one that asks for
/// the same text, mu and grid: the page follows each change's request with a capture request
/// for the text that one answered, whose surface part is then not computed again (the same
/// numbers, computed once).
#[derive(Debug, Default)]
pub struct Reuse(Mutex<Option<Kept>>);

#[derive(Debug)]
struct Kept {
    text: String,
    mu: Option<u64>,
    grid: [usize; 2],
    numbers: SurfaceNumbers,
    mesh: Option<Mesh>,
}

impl Reuse {
    fn take(&self, text: &str, mu: Option<f64>, grid: [usize; 2]) -> Option<Kept> {
        let mut kept = self.0.lock().unwrap_or_else(|e| e.into_inner());
        let hit = kept
            .as_ref()
            .is_some_and(|k| k.text == text && k.mu == mu.map(f64::to_bits) && k.grid == grid);
        if hit {
            kept.take()
        } else {
            None
        }
    }

    fn keep(&self, kept: Kept) {
        *self.0.lock().unwrap_or_else(|e| e.into_inner()) = Some(kept);
    }
}

/// Evaluates `request`: the surface's numbers, the capture when asked, the mesh when asked.
pub fn evaluate(
    request: &EvaluateRequest,
    file: &str,
    watch: &dyn Watch,
    reuse: &Reuse,
) -> Result<Evaluation, EvaluateError> {
    if !(request.delta > 0.0 && request.delta.is_finite()) {
        return Err(EvaluateError::Request(format!(
            "delta must be a positive number, got {}",
            request.delta
        )));
    }
    let [n_s, n_theta] = request.grid;
    if !((2..=400).contains(&n_s) && (2..=400).contains(&n_theta)) {
        return Err(EvaluateError::Request(format!(
            "grid wants two numbers between 2 and 400, got {n_s} {n_theta}"
        )));
    }
    let edited = if request.edits.is_empty() {
        None
    } else {
        Some(apply_edits(&request.config, &request.edits).map_err(EvaluateError::Request)?)
    };
    let text = edited.as_deref().unwrap_or(&request.config);
    let config_error = |e: anyhow::Error| EvaluateError::Config {
        message: format!("{e:#}"),
        config: edited.clone(),
    };
    let start = Instant::now();
    let loaded = Loaded::from_text(text, file).map_err(config_error)?;
    let mu = request.mu.unwrap_or(loaded.config.dynamics.friction);
    if !(mu >= 0.0 && mu.is_finite()) {
        return Err(EvaluateError::Request(format!(
            "mu must be a non-negative number, got {mu}"
        )));
    }
    let kernels = loaded.kernels();
    let kept = reuse
        .take(text, request.mu, request.grid)
        .filter(|k| !request.mesh || k.mesh.is_some());
    let (numbers, mesh) = match kept {
        Some(k) => (k.numbers, k.mesh.filter(|_| request.mesh)),
        None => {
            let (surface, _) = loaded.surface().map_err(config_error)?;
            let numbers = surface_numbers(&surface, kernels, mu);
            // Rows in s that resolve the ribs, as `peristome surface` draws them.
            let mesh = if request.mesh {
                Some(
                    Mesh::resolving_ribs(&surface, kernels, n_s, n_theta, mu)
                        .map_err(|e| EvaluateError::Request(format!("{e:#}")))?,
                )
            } else {
                None
            };
            (numbers, mesh)
        }
    };
    let surface_ms = start.elapsed().as_secs_f64() * 1e3;
    let start = Instant::now();
    let run = if request.capture {
        let options = CaptureOptions {
            seeding: Seeding::spread(request.delta),
            shard: None,
        };
        match capture(&loaded, &options, watch) {
            Ok(run) => Some(run),
            Err(e) if e.is::<Stopped>() => return Err(EvaluateError::Superseded),
            Err(e) => return Err(config_error(e)),
        }
    } else {
        None
    };
    let capture_ms = start.elapsed().as_secs_f64() * 1e3;
    let seeds = run
        .as_ref()
        .map(|run| seed_view(&run.surface, kernels, &run.rows));
    let view = mesh.as_ref().map(|mesh| {
        let outcome = run.as_ref().map(|run| nearest_outcomes(mesh, &run.rows));
        mesh_view(mesh, outcome)
    });
    reuse.keep(Kept {
        text: text.to_string(),
        mu: request.mu.map(f64::to_bits),
        grid: request.grid,
        numbers: numbers.clone(),
        mesh,
    });
    Ok(Evaluation {
        config: edited.clone(),
        name: loaded.config.name.clone(),
        model: loaded.model.name.to_string(),
        numbers,
        capture: run.map(|run| run.summary),
        mesh: view,
        seeds,
        controls: controls(&loaded),
        warnings: loaded.warnings.clone(),
        surface_ms,
        capture_ms,
    })
}

fn controls(loaded: &Loaded) -> Controls {
    let config = &loaded.config;
    let mut base_curve = BTreeMap::new();
    for (key, value) in [("a", config.base_curve.a), ("b", config.base_curve.b)] {
        if let Some(value) = value {
            base_curve.insert(key.to_string(), value);
        }
    }
    Controls {
        declares: ModelInfo::of(loaded.model),
        knots: config.parameters.s.clone(),
        tables: config.parameters.tables.clone(),
        tilt: config.orientation.tilt,
        flaring_scale: config.flaring.scale,
        base_curve,
        ribs: config.ribs.as_ref().map(|r| RibControls {
            height: r.height,
            wavenumber: r.wavenumber,
            sharpness: r.sharpness,
        }),
        constants: config.constants.clone(),
        friction: config.dynamics.friction,
    }
}

fn mesh_view(mesh: &Mesh, outcome: Option<Vec<u8>>) -> MeshView {
    let field = |name: &str| mesh.field(name).expect("Mesh::new makes it");
    MeshView {
        n_s: mesh.n_s,
        n_theta: mesh.n_theta,
        positions: mesh.points.iter().flatten().map(|&v| v as f32).collect(),
        faces: mesh.triangles.iter().flatten().map(|&i| i as u32).collect(),
        height: mesh.points.iter().map(|p| p[2] as f32).collect(),
        friction_ratio: field("friction_ratio")
            .iter()
            .map(|&f| f.is_finite().then_some(f as f32))
            .collect(),
        stable: field("stable").iter().map(|&v| v as u8).collect(),
        outcome,
    }
}

/// The outcome of the seed nearest to each vertex in (s, theta), both halves (found for the
/// right half; a mirrored vertex takes its source's).
fn nearest_outcomes(mesh: &Mesh, rows: &[SeedRow]) -> Vec<u8> {
    let distance =
        |r: &SeedRow, (s, theta): (f64, f64)| (r.s - s).powi(2) + (r.theta - theta).powi(2);
    let half: Vec<u8> = mesh.coordinates[..mesh.right_half]
        .iter()
        .map(|&at| {
            rows.iter()
                .min_by(|a, b| distance(a, at).total_cmp(&distance(b, at)))
                .map_or(3, |r| outcome_code(r.outcome) as u8)
        })
        .collect();
    mesh.source.iter().map(|&k| half[k]).collect()
}

fn seed_view(surface: &Surface, kernels: &dyn SurfaceKernels, rows: &[SeedRow]) -> SeedView {
    let mut jets = vec![0.0; surface.len()];
    let mut positions = Vec::with_capacity(3 * rows.len());
    let mut outcome = Vec::with_capacity(rows.len());
    for row in rows {
        surface.fill(row.s, &mut jets);
        let p = kernels.position(&jets, row.s, row.theta).cartesian;
        positions.extend(p.iter().map(|&v| v as f32));
        outcome.push(outcome_code(row.outcome) as u8);
    }
    SeedView { positions, outcome }
}
