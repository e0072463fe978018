//! The font of every plot's text: DejaVu Sans, shipped as bytes by the `dejavu`
//! crate and registered with plotters' `ab_glyph` rasteriser under the family the
//! plots name, so that a PNG carries its title, labels, ticks and legend on a
//! machine without any system font, and an SVG lays its text out with the same
//! metrics.
use std::sync::OnceLock;

use anyhow::{Result, anyhow};
use plotters::style::{FontStyle, register_font};

/// The family every plot asks for.
pub const FAMILY: &str = "sans-serif";

/// Registers the font once per process; every plot calls it before drawing.
pub fn register() -> Result<()> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            let faces = [
                (FontStyle::Normal, "regular", dejavu::sans::regular()),
                (FontStyle::Bold, "bold", dejavu::sans::bold()),
                (FontStyle::Oblique, "oblique", dejavu::sans::oblique()),
                (FontStyle::Italic, "oblique", dejavu::sans::oblique()),
            ];
            faces.into_iter().try_for_each(|(style, face, bytes)| {
                register_font(FAMILY, style, bytes)
                    .map_err(|_| format!("DejaVu Sans ({face}) is not a font plotters can read"))
            })
        })
        .clone()
        .map_err(|e| anyhow!(e))
}
