//! The swimmer through FMI 3: the same [`EelFmu`] as FMI 2 (the core's
//! `Model` and `CoSimulation`), plus the array variables of [`super::arrays`].
use super::arrays;
use super::eel::EelFmu;
use fmi_core::fmi3::Arrays;

impl Arrays for EelFmu {
    fn array_elements(value_reference: u32) -> Option<&'static [u32]> {
        arrays::find(value_reference).map(|a| a.element_references.as_slice())
    }

    fn independent_variable() -> u32 {
        arrays::TIME_VALUE_REFERENCE
    }

    fn event_indicator_variables() -> &'static [u32] {
        &[arrays::EVENT_INDICATOR_VALUE_REFERENCE]
    }
}
