//! Observation rows copied out of the host's buffers ([`ObsRows`]) and their tensors ([`Obs`]).
//!
//! Planes stay in the dtype the spec declares (u8 planes travel and sit in replay as bytes, a
//! quarter of the memory and PCIe traffic of f32); the network normalises them on the device.

use bot_host_policy::{Batch, PlanesRef};
use bot_host_sdk::{Dtype, EnvSpec};
use tch::{Device, Kind, Tensor};

/// Sizes of one observation row of a spec.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ObsDims {
    /// `[C, H, W]`.
    pub planes: [i64; 3],
    pub planes_f32: bool,
    pub vector: usize,
    pub mask: usize,
}

impl ObsDims {
    pub fn new(spec: &EnvSpec) -> ObsDims {
        let p = &spec.planes;
        ObsDims {
            planes: [p.channels as i64, p.height as i64, p.width as i64],
            planes_f32: p.dtype == Dtype::F32,
            vector: spec.vector.len(),
            mask: spec.action.mask_len(),
        }
    }

    pub fn plane_len(&self) -> usize {
        self.planes.iter().product::<i64>() as usize
    }
}

/// A growable structure-of-arrays of observation rows (planes, vector, mask).
#[derive(Debug, Clone)]
pub struct ObsRows {
    pub dims: ObsDims,
    pub planes_u8: Vec<u8>,
    pub planes_f32: Vec<f32>,
    pub vector: Vec<f32>,
    pub mask: Vec<u8>,
    pub rows: usize,
}

impl ObsRows {
    pub fn new(dims: ObsDims) -> ObsRows {
        ObsRows {
            dims,
            planes_u8: Vec::new(),
            planes_f32: Vec::new(),
            vector: Vec::new(),
            mask: Vec::new(),
            rows: 0,
        }
    }

    pub fn clear(&mut self) {
        self.planes_u8.clear();
        self.planes_f32.clear();
        self.vector.clear();
        self.mask.clear();
        self.rows = 0;
    }

    /// Become a copy of `other`, reusing this buffer's allocations.
    pub fn copy_from(&mut self, other: &ObsRows) {
        self.clear();
        self.extend(other);
    }

    /// Append row `row` of `batch`.
    pub fn push_batch_row(&mut self, batch: &Batch<'_>, row: usize) {
        let n = self.dims.plane_len();
        match batch.planes {
            PlanesRef::U8(p) => self.planes_u8.extend_from_slice(&p[row * n..(row + 1) * n]),
            PlanesRef::F32(p) => self
                .planes_f32
                .extend_from_slice(&p[row * n..(row + 1) * n]),
        }
        self.vector.extend_from_slice(batch.vector_row(row));
        self.mask.extend_from_slice(batch.mask_row(row));
        self.rows += 1;
    }

    /// Append every row of `batch` (`rows` of them).
    pub fn push_batch(&mut self, batch: &Batch<'_>, rows: usize) {
        let n = self.dims.plane_len() * rows;
        match batch.planes {
            PlanesRef::U8(p) => self.planes_u8.extend_from_slice(&p[..n]),
            PlanesRef::F32(p) => self.planes_f32.extend_from_slice(&p[..n]),
        }
        self.vector
            .extend_from_slice(&batch.vector[..self.dims.vector * rows]);
        self.mask
            .extend_from_slice(&batch.mask[..self.dims.mask * rows]);
        self.rows += rows;
    }

    /// Append row `row` of `other`.
    pub fn push_row_of(&mut self, other: &ObsRows, row: usize) {
        let d = self.dims;
        let n = d.plane_len();
        if d.planes_f32 {
            self.planes_f32
                .extend_from_slice(&other.planes_f32[row * n..(row + 1) * n]);
        } else {
            self.planes_u8
                .extend_from_slice(&other.planes_u8[row * n..(row + 1) * n]);
        }
        self.vector
            .extend_from_slice(&other.vector[row * d.vector..(row + 1) * d.vector]);
        self.mask
            .extend_from_slice(&other.mask[row * d.mask..(row + 1) * d.mask]);
        self.rows += 1;
    }

    /// Remove the first row, keeping the allocations (the rest moves up).
    pub fn drop_first(&mut self) {
        if self.rows == 0 {
            return;
        }
        let d = self.dims;
        let n = d.plane_len();
        if d.planes_f32 {
            self.planes_f32.drain(..n);
        } else {
            self.planes_u8.drain(..n);
        }
        self.vector.drain(..d.vector);
        self.mask.drain(..d.mask);
        self.rows -= 1;
    }

    /// Append all rows of `other`.
    pub fn extend(&mut self, other: &ObsRows) {
        self.planes_u8.extend_from_slice(&other.planes_u8);
        self.planes_f32.extend_from_slice(&other.planes_f32);
        self.vector.extend_from_slice(&other.vector);
        self.mask.extend_from_slice(&other.mask);
        self.rows += other.rows;
    }

    pub fn mask_row(&self, row: usize) -> &[u8] {
        &self.mask[row * self.dims.mask..(row + 1) * self.dims.mask]
    }

    /// The rows as tensors on `device`.
    pub fn to_tensors(&self, device: Device) -> Obs {
        let d = self.dims;
        let b = self.rows as i64;
        let [c, h, w] = d.planes;
        let planes = if d.planes_f32 {
            Tensor::from_slice(&self.planes_f32)
        } else {
            Tensor::from_slice(&self.planes_u8)
        };
        Obs {
            planes: planes.view([b, c, h, w]).to_device(device),
            vector: Tensor::from_slice(&self.vector)
                .view([b, d.vector as i64])
                .to_device(device),
            mask: Tensor::from_slice(&self.mask)
                .view([b, d.mask as i64])
                .to_device(device)
                .to_kind(Kind::Bool),
        }
    }
}

/// A batch of observations on a device: planes `[B, C, H, W]` (u8 or f32, raw), vector
/// `[B, F]` f32 (raw), mask `[B, L]` bool.
#[derive(Debug)]
pub struct Obs {
    pub planes: Tensor,
    pub vector: Tensor,
    pub mask: Tensor,
}

impl Obs {
    pub fn rows(&self) -> i64 {
        self.mask.size()[0]
    }

    /// Rows `index` (an i64 tensor on the same device).
    pub fn select(&self, index: &Tensor) -> Obs {
        Obs {
            planes: self.planes.index_select(0, index),
            vector: self.vector.index_select(0, index),
            mask: self.mask.index_select(0, index),
        }
    }

    /// Concatenate along the batch dimension.
    pub fn cat(parts: &[Obs]) -> Obs {
        let pick =
            |f: fn(&Obs) -> &Tensor| Tensor::cat(&parts.iter().map(f).collect::<Vec<_>>(), 0);
        Obs {
            planes: pick(|o| &o.planes),
            vector: pick(|o| &o.vector),
            mask: pick(|o| &o.mask),
        }
    }

    pub fn shallow_clone(&self) -> Obs {
        Obs {
            planes: self.planes.shallow_clone(),
            vector: self.vector.shallow_clone(),
            mask: self.mask.shallow_clone(),
        }
    }
}
