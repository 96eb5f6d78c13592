//! The live error against ground truth: the shadows of the left view scored
//! against a ray-traced reference (`texmap::eval::shadow`), at a quarter of
//! the window's size. The reference is traced on a worker thread whenever
//! the view changes; the GPU side, a small aux frame, runs when it arrives.

use std::sync::{mpsc, Arc};
use texmap::eval::shadow::{self, ShadowRow};
use texmap::reference::raytrace::Bvh;
use texmap::scene::{Camera, Light, Scene};

/// Reference pixels per window pixel, per axis.
pub const SCALE: u32 = 4;

/// What a reference was traced for; a changed key makes it stale.
#[derive(Clone, Debug, PartialEq)]
pub struct Key {
    pub camera: Camera,
    pub light: Light,
    pub size: (u32, u32),
    /// The left configuration's label (its shadow technique and surface).
    pub config: String,
}

type Reference = Vec<Option<(bool, glam::Vec3)>>;

/// The worker and the last score.
#[derive(Default)]
pub struct LiveError {
    bvh: Option<(usize, Arc<Bvh>)>,
    pending: Option<(Key, mpsc::Receiver<Reference>)>,
    /// The reference of `key`, ready to be scored.
    ready: Option<(Key, Reference)>,
    pub last: Option<(Key, ShadowRow)>,
}

impl LiveError {
    /// Starts tracing the reference for `key` unless it is current or being
    /// traced; `scene_id` changes when the scene does.
    pub fn request(&mut self, scene: &Scene, scene_id: usize, key: Key) {
        let current = |k: &Key| *k == key;
        if self.last.as_ref().is_some_and(|(k, _)| current(k))
            || self.pending.as_ref().is_some_and(|(k, _)| current(k))
            || self.ready.as_ref().is_some_and(|(k, _)| current(k))
        {
            return;
        }
        if self.pending.is_some() {
            return; // one at a time; the next request restarts it
        }
        if self.bvh.as_ref().map(|b| b.0) != Some(scene_id) {
            self.bvh = Some((scene_id, Arc::new(Bvh::build(scene))));
        }
        let bvh = self.bvh.as_ref().expect("just built").1.clone();
        let (tx, rx) = mpsc::channel();
        let k = key.clone();
        std::thread::spawn(move || {
            let r = shadow::reference_visibility_in(&bvh, &k.camera, &k.light, k.size.0, k.size.1);
            let _ = tx.send(r);
        });
        self.pending = Some((key, rx));
    }

    /// A traced reference, once (the caller scores it with a GPU frame).
    pub fn take_ready(&mut self) -> Option<(Key, Reference)> {
        if let Some((k, rx)) = &self.pending {
            match rx.try_recv() {
                Ok(r) => {
                    self.ready = Some((k.clone(), r));
                    self.pending = None;
                }
                Err(mpsc::TryRecvError::Empty) => {}
                Err(mpsc::TryRecvError::Disconnected) => self.pending = None,
            }
        }
        self.ready.take()
    }

    pub fn busy(&self) -> bool {
        self.pending.is_some()
    }
}
