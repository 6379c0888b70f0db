//! Pixel rectangles and read-only views of a frame's pixels, in full-frame pixel coordinates
//! (column u, row v; pixel (i, j) has its centre at (i, j), docs/design.md §2).

use helinav_core::ImageFrame;

/// An axis-aligned rectangle of whole pixels: columns `x0 .. x0 + width`, rows
/// `y0 .. y0 + height`, full-frame coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PixelRect {
    /// First column.
    pub x0: u32,
    /// First row.
    pub y0: u32,
    /// Number of columns.
    pub width: u32,
    /// Number of rows.
    pub height: u32,
}

impl PixelRect {
    /// A rectangle from its first column/row and size.
    pub fn new(x0: u32, y0: u32, width: u32, height: u32) -> Self {
        PixelRect {
            x0,
            y0,
            width,
            height,
        }
    }

    /// One past the last column.
    pub fn x1(&self) -> u32 {
        self.x0 + self.width
    }

    /// One past the last row.
    pub fn y1(&self) -> u32 {
        self.y0 + self.height
    }

    /// Number of pixels.
    pub fn area(&self) -> u64 {
        self.width as u64 * self.height as u64
    }

    /// True when the rectangle holds no pixel.
    pub fn is_empty(&self) -> bool {
        self.width == 0 || self.height == 0
    }

    /// The common part of two rectangles (empty when they do not overlap).
    pub fn intersect(&self, o: &PixelRect) -> PixelRect {
        let x0 = self.x0.max(o.x0);
        let y0 = self.y0.max(o.y0);
        let x1 = self.x1().min(o.x1());
        let y1 = self.y1().min(o.y1());
        if x1 <= x0 || y1 <= y0 {
            PixelRect::new(x0, y0, 0, 0)
        } else {
            PixelRect::new(x0, y0, x1 - x0, y1 - y0)
        }
    }

    /// The rectangle grown by `r` pixels on every side, clipped at 0 (not at any maximum).
    pub fn expand(&self, r: u32) -> PixelRect {
        let x0 = self.x0.saturating_sub(r);
        let y0 = self.y0.saturating_sub(r);
        PixelRect::new(x0, y0, self.x1() + r - x0, self.y1() + r - y0)
    }

    /// The rectangle of pixel centres within `[cu − hw, cu + hw] × [cv − hh, cv + hh]`,
    /// clipped to `bounds`. Non-finite input gives an empty rectangle.
    pub fn around(cu: f64, cv: f64, hw: f64, hh: f64, bounds: &PixelRect) -> PixelRect {
        if !(cu.is_finite() && cv.is_finite() && hw.is_finite() && hh.is_finite()) {
            return PixelRect::new(bounds.x0, bounds.y0, 0, 0);
        }
        let lo_u = (cu - hw).ceil().max(bounds.x0 as f64);
        let lo_v = (cv - hh).ceil().max(bounds.y0 as f64);
        let hi_u = (cu + hw).floor().min(bounds.x1() as f64 - 1.0);
        let hi_v = (cv + hh).floor().min(bounds.y1() as f64 - 1.0);
        if hi_u < lo_u || hi_v < lo_v {
            return PixelRect::new(bounds.x0, bounds.y0, 0, 0);
        }
        PixelRect::new(
            lo_u as u32,
            lo_v as u32,
            (hi_u - lo_u) as u32 + 1,
            (hi_v - lo_v) as u32 + 1,
        )
    }

    /// True when pixel (x, y) is inside.
    pub fn contains(&self, x: u32, y: u32) -> bool {
        x >= self.x0 && x < self.x1() && y >= self.y0 && y < self.y1()
    }
}

/// Read access to the pixels of a rectangle of a frame's captured window.
#[derive(Debug, Clone, Copy)]
pub struct View<'a> {
    data: &'a [u8],
    stride: usize,
    origin: (u32, u32),
    rect: PixelRect,
}

impl<'a> View<'a> {
    /// The captured window of a frame, in full-frame coordinates.
    pub fn window(frame: &'a ImageFrame) -> View<'a> {
        let w = frame.window.width();
        let h = frame.window.height();
        View {
            data: frame.window.as_raw(),
            stride: w as usize,
            origin: frame.origin_px,
            rect: PixelRect::new(frame.origin_px.0, frame.origin_px.1, w, h),
        }
    }

    /// A view over a raw row-major 8-bit buffer `width` × `height` whose top-left pixel is
    /// full-frame pixel (0, 0). `None` when the buffer is too short.
    pub fn from_raw(data: &'a [u8], width: u32, height: u32) -> Option<View<'a>> {
        if (data.len() as u64) < width as u64 * height as u64 {
            return None;
        }
        Some(View {
            data,
            stride: width as usize,
            origin: (0, 0),
            rect: PixelRect::new(0, 0, width, height),
        })
    }

    /// The same pixels restricted to `r` (intersected with this view).
    pub fn sub(&self, r: &PixelRect) -> View<'a> {
        View {
            rect: self.rect.intersect(r),
            ..*self
        }
    }

    /// The rectangle this view covers.
    pub fn rect(&self) -> PixelRect {
        self.rect
    }

    /// The pixels of full-frame row `y` inside the view (columns `rect.x0 .. rect.x1`).
    /// `y` must be inside the view.
    #[inline]
    pub fn row(&self, y: u32) -> &'a [u8] {
        debug_assert!(y >= self.rect.y0 && y < self.rect.y1());
        let start =
            (y - self.origin.1) as usize * self.stride + (self.rect.x0 - self.origin.0) as usize;
        &self.data[start..start + self.rect.width as usize]
    }

    /// Pixel value at full-frame (x, y), which must be inside the view.
    #[inline]
    pub fn get(&self, x: u32, y: u32) -> u8 {
        debug_assert!(self.rect.contains(x, y));
        self.data[(y - self.origin.1) as usize * self.stride + (x - self.origin.0) as usize]
    }
}
