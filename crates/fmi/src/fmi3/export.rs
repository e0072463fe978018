//! `export_fmi3!(Model)`: the FMI 3.0 C symbols for one model, every row of the
//! [function table](crate::fmi3_function_table) with the standard's signature
//! (emitted by the shared [`emit_exports!`](crate::emit_exports)). Invoke it
//! once per shared library. Its symbols (`fmi3...`) and those of
//! [`export_fmi2!`](crate::export_fmi2) (`fmi2...`) have different names, so
//! one library may carry both.

#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        #[doc(hidden)]
        pub mod fmi3_exports {
            // The standard's names; `-> ()` of fmi3FreeInstance comes from the table;
            // GetVersion forwards to a safe function.
            #![allow(
                non_snake_case,
                clippy::missing_safety_doc,
                clippy::unused_unit,
                clippy::useless_conversion,
                clippy::too_many_arguments,
                unused_unsafe
            )]
            use super::*;
            use ::std::ffi::c_char;
            use $crate::emit_exports;
            use $crate::fmi3::types::*;

            $crate::fmi3_function_table!(emit_exports, fmi3, $model);
        }
    };
}
