//! Continuous positions and grid cells (docs/games.md §3.1: the map has continuous positions).
//!
//! All arithmetic is `f32`, as in the original engine, so that distances, rounding and
//! collision checks come out the same.

/// A grid cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Coord {
    pub x: i32,
    pub y: i32,
}

impl Coord {
    pub const fn new(x: i32, y: i32) -> Self {
        Coord { x, y }
    }
}

/// A continuous position; cell `(i, j)` is centred on the point `(i, j)`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PointF {
    pub x: f32,
    pub y: f32,
}

impl PointF {
    pub const fn new(x: f32, y: f32) -> Self {
        PointF { x, y }
    }

    pub fn from_coord(c: Coord) -> Self {
        PointF::new(c.x as f32, c.y as f32)
    }

    /// The cell a point lies in: round half up, then truncate toward zero (as a C cast does).
    /// ELF's `(int)(x + 0.5)` adds a double `0.5`, so the sum is taken in f64: in f32,
    /// 0.49999997 + 0.5 would round up to 1.0 and put the point in the next cell.
    pub fn to_coord(self) -> Coord {
        Coord::new(
            (f64::from(self.x) + 0.5) as i32,
            (f64::from(self.y) + 0.5) as i32,
        )
    }

    pub fn l2_sqr(self, other: PointF) -> f32 {
        let dx = self.x - other.x;
        let dy = self.y - other.y;
        dx * dx + dy * dy
    }

    /// Scale down to length `mag` if longer.
    pub fn trunc(self, mag: f32) -> PointF {
        let l = (self.x * self.x + self.y * self.y).sqrt();
        if l > mag {
            PointF::new(self.x * (mag / l), self.y * (mag / l))
        } else {
            self
        }
    }

    pub fn ccw90(self) -> PointF {
        PointF::new(-self.y, self.x)
    }

    pub fn cw90(self) -> PointF {
        PointF::new(self.y, -self.x)
    }

    pub fn offset(self, dx: f32, dy: f32) -> PointF {
        PointF::new(self.x + dx, self.y + dy)
    }
}

impl std::ops::Add for PointF {
    type Output = PointF;
    fn add(self, o: PointF) -> PointF {
        PointF::new(self.x + o.x, self.y + o.y)
    }
}

impl std::ops::Sub for PointF {
    type Output = PointF;
    fn sub(self, o: PointF) -> PointF {
        PointF::new(self.x - o.x, self.y - o.y)
    }
}
