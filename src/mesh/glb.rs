//! Binary glTF 2.0 (`.glb`) for Blender and web viewers: one indexed triangle list with
//! POSITION, NORMAL, COLOR_0 and every field as an application attribute `_NAME` (32-bit
//! floats; categorical codes as whole numbers, their meanings in `asset.extras`).
//!
//! Written by hand: the container is a 12-byte header and two padded chunks, and the JSON is a
//! few objects that serde_json writes directly (gltf-json's typed builders need several times
//! the code for the same document); the tests read it back with the `gltf` crate.

use serde_json::{json, Value};

use super::{categories, Mesh, CATEGORIES};

/// glTF's codes: component types, buffer-view targets, the triangle-list mode.
const FLOAT: u32 = 5126;
const UNSIGNED_INT: u32 = 5125;
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;
const TRIANGLES: u32 = 4;

/// Non-finite F/N (a horizontal normal) as a large float, as in the text formats.
fn finite_f32(v: f64) -> f32 {
    if v.is_finite() {
        v as f32
    } else {
        1e30
    }
}

pub(super) fn write(mesh: &Mesh, name: &str, lo: f64, hi: f64) -> Vec<u8> {
    let n = mesh.points.len();
    let mut bin: Vec<u8> = Vec::new();
    let mut views: Vec<Value> = Vec::new();
    let mut accessors: Vec<Value> = Vec::new();
    // One buffer view and accessor per attribute, tightly packed (every element 4-byte aligned).
    let mut push = |bin: &mut Vec<u8>, bytes: Vec<u8>, target: u32, accessor: Value| {
        views.push(json!({
            "buffer": 0,
            "byteOffset": bin.len(),
            "byteLength": bytes.len(),
            "target": target,
        }));
        bin.extend_from_slice(&bytes);
        let mut accessor = accessor;
        accessor["bufferView"] = json!(views.len() - 1);
        accessors.push(accessor);
        accessors.len() - 1
    };
    let floats = |values: &mut dyn Iterator<Item = f32>| -> Vec<u8> {
        values.flat_map(f32::to_le_bytes).collect()
    };
    let points: Vec<[f32; 3]> = mesh.points.iter().map(|p| p.map(|c| c as f32)).collect();
    let (mut min, mut max) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
    for p in &points {
        for k in 0..3 {
            min[k] = min[k].min(p[k]);
            max[k] = max[k].max(p[k]);
        }
    }
    let position = push(
        &mut bin,
        floats(&mut points.iter().flatten().copied()),
        ARRAY_BUFFER,
        json!({"componentType": FLOAT, "count": n, "type": "VEC3", "min": min, "max": max}),
    );
    let normal = push(
        &mut bin,
        floats(&mut mesh.normals.iter().flatten().map(|&c| c as f32)),
        ARRAY_BUFFER,
        json!({"componentType": FLOAT, "count": n, "type": "VEC3"}),
    );
    let colours = mesh.colours(name, lo, hi);
    let colour = push(
        &mut bin,
        floats(&mut colours.iter().flatten().map(|&c| c as f32)),
        ARRAY_BUFFER,
        json!({"componentType": FLOAT, "count": n, "type": "VEC3"}),
    );
    let mut attributes = json!({"POSITION": position, "NORMAL": normal, "COLOR_0": colour});
    for (field, values) in &mesh.fields {
        let accessor = push(
            &mut bin,
            floats(&mut values.iter().map(|&v| finite_f32(v))),
            ARRAY_BUFFER,
            json!({"componentType": FLOAT, "count": n, "type": "SCALAR"}),
        );
        attributes[format!("_{}", field.to_uppercase())] = json!(accessor);
    }
    let indices = push(
        &mut bin,
        mesh.triangles
            .iter()
            .flatten()
            .flat_map(|&k| (k as u32).to_le_bytes())
            .collect(),
        ELEMENT_ARRAY_BUFFER,
        json!({"componentType": UNSIGNED_INT, "count": 3 * mesh.triangles.len(), "type": "SCALAR"}),
    );
    let codes: serde_json::Map<String, Value> = CATEGORIES
        .iter()
        .filter(|(field, _)| mesh.field(field).is_some())
        .map(|(field, c)| (format!("_{}", field.to_uppercase()), json!(c)))
        .collect();
    let document = json!({
        "asset": {
            "version": "2.0",
            "generator": concat!("peristome ", env!("CARGO_PKG_VERSION")),
            "extras": {
                "coloured_by": name,
                "categorical_codes": codes,
                "halves": "both, welded on the symmetry plane x = 0",
            },
        },
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "name": "peristome"}],
        "meshes": [{
            "name": "peristome surface",
            "primitives": [{
                "attributes": attributes,
                "indices": indices,
                "material": 0,
                "mode": TRIANGLES,
            }],
        }],
        "materials": [{
            "name": if categories(name).is_some() { "categorical colours" } else { "field colours" },
            "pbrMetallicRoughness": {"baseColorFactor": [1.0, 1.0, 1.0, 1.0], "metallicFactor": 0.0, "roughnessFactor": 1.0},
            "doubleSided": true,
        }],
        "buffers": [{"byteLength": bin.len()}],
        "bufferViews": views,
        "accessors": accessors,
    });
    container(
        &serde_json::to_vec(&document).expect("JSON of numbers and strings"),
        bin,
    )
}

/// The GLB container: header (magic, version 2, length), the JSON chunk padded with spaces,
/// the binary chunk padded with zeros, each chunk a multiple of 4 bytes.
fn container(json: &[u8], mut bin: Vec<u8>) -> Vec<u8> {
    let mut json = json.to_vec();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    let word = |out: &mut Vec<u8>, w: u32| out.extend_from_slice(&w.to_le_bytes());
    word(&mut out, 0x4654_6C67); // "glTF"
    word(&mut out, 2);
    word(&mut out, total as u32);
    word(&mut out, json.len() as u32);
    word(&mut out, 0x4E4F_534A); // "JSON"
    out.extend_from_slice(&json);
    word(&mut out, bin.len() as u32);
    word(&mut out, 0x004E_4942); // "BIN\0"
    out.extend_from_slice(&bin);
    out
}
