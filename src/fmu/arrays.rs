//! The FMI 3 array variables: each is made of scalar rows of the variable
//! table (`name[1]`, `name[2]`, ... in order), which stay the FMI 2 variables.
//! Only a name and a value reference are declared here; everything else
//! (unit, causality, variability, the elements' value references) is read
//! from the rows, so the two views cannot disagree.
use std::sync::OnceLock;

use super::variables::{self, Variable};

/// The independent variable FMI 3 requires (`time`, s): value reference 0,
/// unused by the table. The FMI 3 front end answers it with the instance time.
pub const TIME_VALUE_REFERENCE: u32 = 0;

/// The variable FMI 3 requires for the model-exchange event indicator (the
/// phase's distance to the next cycle-sample level, see `fmu::exchange`):
/// value reference 600, unused by the table; the FMI 3 front end answers it
/// from the event-indicator vector. FMI 2 has no such variable.
pub const EVENT_INDICATOR_VALUE_REFERENCE: u32 = 600;
/// Its name and description in the FMI 3 modelDescription.xml.
pub const EVENT_INDICATOR_NAME: &str = "event.cycle_sample";
pub const EVENT_INDICATOR_DESCRIPTION: &str = "Event indicator of Model Exchange: the wave phase's distance to the next cycle-sample level (crosses zero at each sample)";

/// An array variable and its element rows, in element order.
pub struct ArrayVariable {
    pub name: &'static str,
    pub value_reference: u32,
    pub description: &'static str,
    pub elements: Vec<&'static Variable>,
    pub element_references: Vec<u32>,
}

/// Name, value reference and description of each array variable (value
/// references 500 on, unused by the scalar rows).
const DECLARED: &[(&str, u32, &str)] = &[
    (
        "torque.bending",
        500,
        "Bending moments C at X = 0.1 L, 0.2 L, ..., 0.9 L",
    ),
    (
        "torque.pitch_bending",
        501,
        "Bending moments in the vertical plane C.t2 at X = 0.1 L, 0.2 L, ..., 0.9 L",
    ),
    (
        "torque.torsion",
        502,
        "Torsional moments C.t1 at X = 0.1 L, 0.2 L, ..., 0.9 L",
    ),
    (
        "gait.curvature",
        503,
        "Law 4: yaw-plane curvatures at the eight control points X = 0, L/7, ..., L, interpolated by a not-a-knot cubic spline",
    ),
];

/// The rows `name[1]`, `name[2]`, ... of the table, in that order.
fn element_rows(name: &str) -> Vec<&'static Variable> {
    let mut rows = Vec::new();
    while let Some(row) = variables::variables()
        .iter()
        .find(|v| v.name == format!("{name}[{}]", rows.len() + 1))
    {
        rows.push(row);
    }
    rows
}

/// Every array variable.
pub fn arrays() -> &'static [ArrayVariable] {
    static ARRAYS: OnceLock<Vec<ArrayVariable>> = OnceLock::new();
    ARRAYS.get_or_init(|| {
        DECLARED
            .iter()
            .map(|&(name, value_reference, description)| {
                let elements = element_rows(name);
                ArrayVariable {
                    name,
                    value_reference,
                    description,
                    element_references: elements.iter().map(|v| v.value_reference).collect(),
                    elements,
                }
            })
            .collect()
    })
}

/// The array variable with value reference `value_reference`, if any.
pub fn find(value_reference: u32) -> Option<&'static ArrayVariable> {
    arrays()
        .iter()
        .find(|a| a.value_reference == value_reference)
}

/// Whether a scalar row is an element of an array variable.
pub fn is_element(v: &Variable) -> bool {
    arrays()
        .iter()
        .any(|a| a.element_references.contains(&v.value_reference))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_array_has_its_elements_of_one_unit_and_causality() {
        for a in arrays() {
            let expected = if a.name == "gait.curvature" { 8 } else { 9 };
            assert_eq!(a.elements.len(), expected, "{}", a.name);
            let first = a.elements[0];
            for e in &a.elements {
                assert_eq!(
                    (e.unit, e.causality, e.variability, e.var_type),
                    (
                        first.unit,
                        first.causality,
                        first.variability,
                        first.var_type
                    ),
                    "{}",
                    e.name
                );
            }
        }
    }

    #[test]
    fn array_and_time_value_references_are_unused_by_scalar_rows() {
        assert!(
            variables::variables()
                .iter()
                .all(|v| v.value_reference != TIME_VALUE_REFERENCE)
        );
        for a in arrays() {
            assert!(
                variables::variables()
                    .iter()
                    .all(|v| v.value_reference != a.value_reference),
                "{}",
                a.name
            );
        }
    }
}
