//! PDF output: the SVG a figure drew, converted by `usvg` + `svg2pdf` (pure Rust), with the
//! bundled DejaVu fonts loaded into usvg's font database (no system fonts), one page at
//! 300 dpi (a 1050-px-wide figure is a 3.5-in page).

use std::sync::{Arc, OnceLock};

/// Pixels per inch of the figures: the PDF page is the SVG's size at this resolution.
pub const DPI: f32 = 300.0;

fn fontdb() -> Arc<usvg::fontdb::Database> {
    static DB: OnceLock<Arc<usvg::fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = usvg::fontdb::Database::new();
        db.load_font_data(dejavu::sans::regular().to_vec());
        db.load_font_data(dejavu::sans::bold().to_vec());
        db.set_sans_serif_family("DejaVu Sans");
        Arc::new(db)
    })
    .clone()
}

/// The PDF of an SVG document (one page, `DPI`).
pub fn svg_to_pdf(svg: &str) -> Result<Vec<u8>, String> {
    let opt = usvg::Options {
        fontdb: fontdb(),
        font_family: "DejaVu Sans".into(),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &opt).map_err(|e| format!("pdf: the SVG: {e}"))?;
    svg2pdf::to_pdf(
        &tree,
        svg2pdf::ConversionOptions::default(),
        svg2pdf::PageOptions { dpi: DPI },
    )
    .map_err(|e| format!("pdf: {e}"))
}
