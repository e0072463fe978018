//! The importer's side of the FMI C API, for the tests and tools that load an
//! FMU built with `fmi-core` (ours): one binding instead of one per user.
//!
//! A crate of its own, not a feature of `fmi-core`: cargo unifies the features
//! of a package across a build, so an `importer` feature switched on by a test
//! or by fmu-build would also link libloading into the FMU's shared library
//! whenever they are built together; a separate crate can never do that.
//!
//! - [`fmi2`]: the FMI 2.0 C types (those of `fmi-core`, the same headers), the
//!   table of function pointers generated from `fmi-core`'s one function table
//!   (so the FMU's exported signatures and the importer's cannot drift apart),
//!   a loader over libloading, and the logger shim.
//! - [`fmi3`]: the same for FMI 3.0 (its log callback is not variadic: no shim
//!   needed).
//!
//! What both share is here: the emitter of the function-pointer table and the
//! loaded library that owns it ([`Loaded`]).
use std::ops::Deref;
use std::path::Path;

pub mod fmi2;
pub mod fmi3;

/// A table of function pointers resolved by name from a loaded library.
pub trait Resolve: Sized {
    /// # Safety
    /// `library`'s symbols of these names have the standard's signatures.
    unsafe fn resolve(library: &libloading::Library) -> Result<Self, String>;
}

/// From a function table of `fmi-core`: one field per FMI function, named as
/// in C, and its [`Resolve`]. Invoked as
/// `fmi_core::fmiN_function_table!(emit_function_pointers)`.
macro_rules! emit_function_pointers {
    (
        []
        without_instance {
            $( fn $fname:ident ( $($_farg:ident : $fty:ty),* ) -> $fret:ty => $_ft:ident $_fc:tt ; )*
        }
        with_instance {
            $( $_v:ident [$_m:expr] fn $name:ident ( $($_arg:ident : $ty:ty),* ) -> $ret:ty
                => $_t:ident $_c:tt ; )*
        }
    ) => {
        /// Every function of the table, resolved by name from a loaded library.
        pub struct Functions {
            $(pub $fname: unsafe extern "C" fn($($fty),*) -> $fret,)*
            $(pub $name: unsafe extern "C" fn($($ty),*) -> $ret,)*
        }

        impl $crate::Resolve for Functions {
            unsafe fn resolve(library: &libloading::Library) -> Result<Functions, String> {
                Ok(Functions {
                    // SAFETY (every symbol): the caller's guarantee on signatures.
                    $($fname: unsafe { $crate::symbol(library, concat!(stringify!($fname), "\0"))? },)*
                    $($name: unsafe { $crate::symbol(library, concat!(stringify!($name), "\0"))? },)*
                })
            }
        }
    };
}
pub(crate) use emit_function_pointers;

/// The function pointer named `name` (NUL-terminated).
///
/// # Safety
/// The symbol has type `T`.
unsafe fn symbol<T: Copy>(library: &libloading::Library, name: &str) -> Result<T, String> {
    // SAFETY: the caller's guarantee on the type.
    let symbol = unsafe { library.get::<T>(name.as_bytes()) };
    symbol
        .map(|s| *s)
        .map_err(|e| format!("symbol {} missing: {e}", name.trim_end_matches('\0')))
}

/// A loaded FMU library and its functions `F` (reached through `Deref`), valid
/// as long as the library is.
pub struct Loaded<F> {
    functions: F,
    _library: libloading::Library,
}

impl<F: Resolve> Loaded<F> {
    /// Loads the shared library at `path` and resolves every function of `F`.
    ///
    /// # Safety
    /// Loading runs the library's initialisers, and its symbols are trusted to
    /// have the standard's signatures: `path` must be the library of an FMU of
    /// that FMI version (ours: its initialisers are the Rust runtime's).
    /// Function pointers copied out must not be called after the `Loaded` is
    /// dropped.
    pub unsafe fn load(path: &Path) -> Result<Self, String> {
        // SAFETY: the caller's guarantee on the library.
        let library = unsafe { libloading::Library::new(path) }
            .map_err(|e| format!("cannot load {}: {e}", path.display()))?;
        // SAFETY: the caller's guarantee on the signatures.
        let functions = unsafe { F::resolve(&library) }?;
        Ok(Loaded {
            functions,
            _library: library,
        })
    }
}

impl<F> Deref for Loaded<F> {
    type Target = F;
    fn deref(&self) -> &F {
        &self.functions
    }
}
