//! Shared plotting setup: plotters is built without system fonts (DEPENDENCIES.md), so the
//! bundled DejaVu font is registered once before any text is drawn, PNG or SVG.

use plotters::style::FontStyle;
use std::sync::Once;

static FONTS: Once = Once::new();

/// Registers the bundled font under the family names the plots use ("sans-serif").
/// Call before drawing any text; cheap after the first call.
pub fn init_fonts() {
    FONTS.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
        let _ = plotters::style::register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold());
    });
}
