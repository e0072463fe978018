//! The FMI 3 array variables: each is made of scalar rows of the variable
//! table (`name[1]`, `name[2]`, ... in order), which stay the FMI 2 variables.
//! Only a name and a value reference are declared here; everything else
//! (unit, causality, variability, the elements' value references) is read
//! from the rows, so the two views cannot disagree.
use std::sync::OnceLock;

use crate::model::layout::CONTROL_CURVATURE;
use crate::model::params::CONTROL_POINTS;

use super::exchange::FIRST_INPUT;
use super::variables::{self, VarType, Variable};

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

/// The value reference of the first array variable; the station groups'
/// follow in their order, then the control curvatures (value references 500
/// on, unused by the scalar rows).
const FIRST_ARRAY: u32 = 500;

/// The law-4 curvatures' description as one array.
const CONTROL_CURVATURE_DESCRIPTION: &str = "Law 4: yaw-plane curvatures at the eight control points X = 0, L/7, ..., L, interpolated by a not-a-knot cubic spline";

/// The array of the rows with value references `elements`, named after its
/// first element (`name[1]`).
fn array_of_rows(
    value_reference: u32,
    description: &'static str,
    elements: impl Iterator<Item = u32>,
) -> ArrayVariable {
    let elements: Vec<&'static Variable> = elements
        .map(|vr| {
            variables::find(VarType::Real, vr)
                .unwrap_or_else(|| panic!("value reference {vr} is a Real row"))
        })
        .collect();
    let name = elements[0]
        .name
        .strip_suffix("[1]")
        .unwrap_or_else(|| panic!("{} is the first element of an array", elements[0].name));
    ArrayVariable {
        name,
        value_reference,
        description,
        element_references: elements.iter().map(|v| v.value_reference).collect(),
        elements,
    }
}

/// Every array variable: one per group of bending stations
/// ([`variables::STATION_GROUPS`]), and the law-4 curvatures (the layout's
/// `CONTROL_CURVATURE` inputs).
pub fn arrays() -> &'static [ArrayVariable] {
    static ARRAYS: OnceLock<Vec<ArrayVariable>> = OnceLock::new();
    ARRAYS.get_or_init(|| {
        let stations = variables::STATION_GROUPS.iter().zip(FIRST_ARRAY..);
        let mut arrays: Vec<ArrayVariable> = stations
            .map(|(group, value_reference)| {
                let description = Box::leak(group.whole_description().into_boxed_str());
                array_of_rows(value_reference, description, group.value_references())
            })
            .collect();
        let curvatures =
            (CONTROL_CURVATURE..CONTROL_CURVATURE + CONTROL_POINTS).map(|k| FIRST_INPUT + k as u32);
        arrays.push(array_of_rows(
            FIRST_ARRAY + arrays.len() as u32,
            CONTROL_CURVATURE_DESCRIPTION,
            curvatures,
        ));
        arrays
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

    /// Each array's k-th element is the row `name[k]`, and the arrays are
    /// the declared groups: the three of the bending stations and the control
    /// curvatures.
    #[test]
    fn each_array_gathers_its_group_in_order() {
        let names: Vec<&str> = arrays().iter().map(|a| a.name).collect();
        assert_eq!(
            names,
            [
                "torque.bending",
                "torque.pitch_bending",
                "torque.torsion",
                "gait.curvature"
            ]
        );
        for a in arrays() {
            for (k, e) in a.elements.iter().enumerate() {
                assert_eq!(e.name, format!("{}[{}]", a.name, k + 1));
            }
        }
        assert_eq!(
            arrays()[0].description,
            "Bending moments C at X = 0.1 L, 0.2 L, ..., 0.9 L"
        );
        assert_eq!(find(503).map(|a| a.elements.len()), Some(CONTROL_POINTS));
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
