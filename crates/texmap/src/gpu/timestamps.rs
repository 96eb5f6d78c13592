//! GPU timing with timestamp queries, for `eval` and `bench`.
//!
//! A [`GpuTimer`] hands out pairs of query slots for render passes
//! (`timestamp_writes`) and resolves them to milliseconds. Where the adapter
//! has no TIMESTAMP_QUERY feature, every timing is `None`.

use super::GpuContext;
use crate::Result;

pub struct GpuTimer {
    set: Option<wgpu::QuerySet>,
    resolve: Option<wgpu::Buffer>,
    capacity: u32,
    used: u32,
    period_ns: f32,
}

impl GpuTimer {
    /// A timer with room for `pairs` begin/end measurements.
    pub fn new(ctx: &GpuContext, pairs: u32) -> Self {
        let capacity = pairs * 2;
        if !ctx.features.timestamp_query || capacity == 0 {
            return GpuTimer {
                set: None,
                resolve: None,
                capacity,
                used: 0,
                period_ns: 1.0,
            };
        }
        let set = ctx.device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("gpu timer"),
            ty: wgpu::QueryType::Timestamp,
            count: capacity,
        });
        let resolve = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("gpu timer resolve"),
            size: capacity as u64 * 8,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        GpuTimer {
            set: Some(set),
            resolve: Some(resolve),
            capacity,
            used: 0,
            period_ns: ctx.queue.get_timestamp_period(),
        }
    }

    pub fn enabled(&self) -> bool {
        self.set.is_some()
    }

    /// Reserves the next two queries (a pass's beginning and end): their
    /// first index and the set, or `None` when timing is off or the timer is
    /// full.
    fn reserve_pair(&mut self) -> Option<(u32, &wgpu::QuerySet)> {
        if self.set.is_none() || self.used + 2 > self.capacity {
            return None;
        }
        let i = self.used;
        self.used += 2;
        Some((i, self.set.as_ref()?))
    }

    /// Timestamp writes for the next pass, or `None` when timing is off or
    /// the timer is full. Returns the measurement's index with it.
    pub fn pass_writes(&mut self) -> Option<(usize, wgpu::RenderPassTimestampWrites<'_>)> {
        let (i, set) = self.reserve_pair()?;
        Some((
            (i / 2) as usize,
            wgpu::RenderPassTimestampWrites {
                query_set: set,
                beginning_of_pass_write_index: Some(i),
                end_of_pass_write_index: Some(i + 1),
            },
        ))
    }

    /// Compute-pass variant of [`GpuTimer::pass_writes`].
    pub fn compute_writes(&mut self) -> Option<(usize, wgpu::ComputePassTimestampWrites<'_>)> {
        let (i, set) = self.reserve_pair()?;
        Some((
            (i / 2) as usize,
            wgpu::ComputePassTimestampWrites {
                query_set: set,
                beginning_of_pass_write_index: Some(i),
                end_of_pass_write_index: Some(i + 1),
            },
        ))
    }

    /// Writes a timestamp into the encoder itself (needs
    /// TIMESTAMP_QUERY_INSIDE_ENCODERS); two consecutive marks form a pair.
    pub fn mark(&mut self, enc: &mut wgpu::CommandEncoder) -> bool {
        let Some(set) = &self.set else {
            return false;
        };
        if self.used >= self.capacity {
            return false;
        }
        enc.write_timestamp(set, self.used);
        self.used += 1;
        true
    }

    /// Resolves the used queries (call after the passes were recorded in
    /// `enc`, before it is submitted).
    pub fn resolve(&self, enc: &mut wgpu::CommandEncoder) {
        if let (Some(set), Some(buf)) = (&self.set, &self.resolve) {
            if self.used > 0 {
                enc.resolve_query_set(set, 0..self.used, buf, 0);
            }
        }
    }

    /// Milliseconds of each measured pair, after the encoder was submitted.
    pub fn read_ms(&self, ctx: &GpuContext) -> Result<Vec<f64>> {
        Ok(self
            .read_ticks(ctx)?
            .chunks_exact(2)
            .map(|p| self.ticks_to_ms(p[1].saturating_sub(p[0])))
            .collect())
    }

    /// Milliseconds between consecutive [`GpuTimer::mark`]s.
    pub fn read_intervals_ms(&self, ctx: &GpuContext) -> Result<Vec<f64>> {
        Ok(self
            .read_ticks(ctx)?
            .windows(2)
            .map(|p| self.ticks_to_ms(p[1].saturating_sub(p[0])))
            .collect())
    }

    fn ticks_to_ms(&self, ticks: u64) -> f64 {
        ticks as f64 * self.period_ns as f64 / 1e6
    }

    fn read_ticks(&self, ctx: &GpuContext) -> Result<Vec<u64>> {
        let Some(resolve) = &self.resolve else {
            return Ok(Vec::new());
        };
        if self.used == 0 {
            return Ok(Vec::new());
        }
        let size = self.used as u64 * 8;
        let staging = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("gpu timer staging"),
            size,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut enc = ctx.device.create_command_encoder(&Default::default());
        enc.copy_buffer_to_buffer(resolve, 0, &staging, 0, size);
        ctx.queue.submit([enc.finish()]);
        let slice = staging.slice(..);
        slice.map_async(wgpu::MapMode::Read, |_| {});
        ctx.check()?;
        let ticks: Vec<u64> = {
            let view = slice
                .get_mapped_range()
                .map_err(|e| crate::Error::Gpu(format!("timestamp map failed: {e}")))?;
            bytemuck::pod_collect_to_vec(&view)
        };
        staging.unmap();
        Ok(ticks)
    }
}

/// One span's timestamp writes shared by two passes in turn: the first
/// pass writes its beginning, the second its end.
pub fn split_writes(
    w: wgpu::RenderPassTimestampWrites<'_>,
) -> (
    wgpu::RenderPassTimestampWrites<'_>,
    wgpu::RenderPassTimestampWrites<'_>,
) {
    (
        wgpu::RenderPassTimestampWrites {
            query_set: w.query_set,
            beginning_of_pass_write_index: w.beginning_of_pass_write_index,
            end_of_pass_write_index: None,
        },
        wgpu::RenderPassTimestampWrites {
            query_set: w.query_set,
            beginning_of_pass_write_index: None,
            end_of_pass_write_index: w.end_of_pass_write_index,
        },
    )
}
