//! Helpers shared by the physics crate's integration tests.
use eel_physics::Outputs;

/// Every number an `Outputs` holds, by field name (vectors flattened).
pub fn numbers(o: &Outputs) -> Vec<(String, f64)> {
    let serde_json::Value::Object(map) = serde_json::to_value(o).unwrap() else {
        unreachable!("Outputs is a struct")
    };
    let mut out = Vec::new();
    for (name, v) in map {
        match v {
            serde_json::Value::Array(items) => {
                for (i, x) in items.iter().enumerate() {
                    out.push((format!("{name}[{i}]"), x.as_f64().unwrap()));
                }
            }
            x => out.push((name, x.as_f64().unwrap())),
        }
    }
    out
}
