//! The emitter of the `extern "C"` symbols, shared by the front ends: given
//! `[version Model]` and a function table's rows, one symbol per row with the
//! standard's signature, forwarding to `$crate::version::api::target::<Model>`
//! (rows on an instance pass their `Function` first), its answer converted into
//! the C return type (the shared functions of `core::entries` answer the core's
//! `Status`). Used by
//! [`export_fmi2!`](crate::export_fmi2) and [`export_fmi3!`](crate::export_fmi3).

#[doc(hidden)]
#[macro_export]
macro_rules! emit_exports {
    (
        [$version:ident $model:ty]
        without_instance {
            $( fn $fname:ident ( $($farg:ident : $fty:ty),* ) -> $fret:ty
                => $ftarget:ident ( $($fe:expr),* ) ; )*
        }
        with_instance {
            $( $variant:ident [$mask:expr] fn $name:ident ( $($arg:ident : $ty:ty),* ) -> $ret:ty
                => $target:ident ( $($e:expr),* ) ; )*
        }
    ) => {
        $(
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $fname($($farg: $fty),*) -> $fret {
                // SAFETY: the importer's arguments, forwarded unchanged under the
                // standard's contract (the safety contract of `fmi_core::fmiN::api`).
                unsafe { $crate::$version::api::$ftarget::<$model>($($fe),*) }.into()
            }
        )*
        $(
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret {
                // SAFETY: the importer's arguments, forwarded unchanged under the
                // standard's contract (the safety contract of `fmi_core::fmiN::api`).
                unsafe {
                    $crate::$version::api::$target::<$model>($crate::$version::Function::$variant, $($e),*)
                }
                .into()
            }
        )*
    };
}
