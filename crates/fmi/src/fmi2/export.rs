//! `export_fmi2!(Model)`: the FMI 2.0 C symbols for one model, every row of the
//! [function table](crate::fmi2_function_table) with the standard's signature
//! (emitted by the shared [`emit_exports!`](crate::emit_exports)). Invoke it
//! once per shared library (two invocations would define the symbols twice).

#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        #[doc(hidden)]
        pub mod fmi2_exports {
            // The standard's names; `-> ()` of fmi2FreeInstance comes from the table;
            // GetVersion and GetTypesPlatform forward to safe functions.
            #![allow(
                non_snake_case,
                clippy::missing_safety_doc,
                clippy::unused_unit,
                clippy::useless_conversion,
                unused_unsafe
            )]
            use super::*;
            use ::std::ffi::c_char;
            use $crate::emit_exports;
            use $crate::fmi2::types::*;

            $crate::fmi2_function_table!(emit_exports, fmi2, $model);
        }
    };
}
