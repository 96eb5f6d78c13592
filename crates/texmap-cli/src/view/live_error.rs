//! The live error against ground truth: the shadows of the left view scored
//! against a ray-traced reference (`texmap::eval::shadow`), at a quarter of
//! the window's size. The reference is traced on a worker thread whenever
//! the view changes; the GPU side, a small aux frame, runs when it arrives
//! and again whenever the configuration changes, against the same reference.

use super::panels::Config;
use std::sync::{mpsc, Arc};
use texmap::eval::shadow::{self, ShadowRow};
use texmap::reference::raytrace::Bvh;
use texmap::scene::{Camera, Light, Scene};

/// Reference pixels per window pixel, per axis.
pub const SCALE: u32 = 4;

/// What a reference is traced for; a changed key makes it stale.
#[derive(Clone, Debug, PartialEq)]
pub struct Key {
    pub camera: Camera,
    pub light: Light,
    pub size: (u32, u32),
    /// Changes whenever the scene does.
    pub scene_id: usize,
}

pub type Reference = Vec<Option<(bool, glam::Vec3)>>;

/// The worker, the latest reference and the last score.
#[derive(Default)]
pub struct LiveError {
    bvh: Option<(usize, Arc<Bvh>)>,
    pending: Option<(Key, mpsc::Receiver<Reference>)>,
    /// The latest reference traced, kept to score other configurations of
    /// the same view.
    reference: Option<(Key, Arc<Reference>)>,
    /// The last score: for which reference and which configuration.
    pub last: Option<(Key, Config, ShadowRow)>,
}

impl LiveError {
    /// Starts tracing the reference for `key` unless it is current or being
    /// traced.
    pub fn request(&mut self, scene: &Scene, key: Key) {
        let current = |k: &Key| *k == key;
        if self.reference.as_ref().is_some_and(|(k, _)| current(k))
            || self.pending.as_ref().is_some_and(|(k, _)| current(k))
        {
            return;
        }
        if self.pending.is_some() {
            return; // one at a time; the next request restarts it
        }
        if self.bvh.as_ref().map(|b| b.0) != Some(key.scene_id) {
            self.bvh = Some((key.scene_id, Arc::new(Bvh::build(scene))));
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

    /// The reference to score `config` against, when the last score is not
    /// of that reference and configuration (the caller scores it with a
    /// GPU frame and stores it in `last`).
    pub fn unscored(&mut self, config: &Config) -> Option<(Key, Arc<Reference>)> {
        if let Some((k, rx)) = &self.pending {
            match rx.try_recv() {
                Ok(r) => {
                    self.reference = Some((k.clone(), Arc::new(r)));
                    self.pending = None;
                }
                Err(mpsc::TryRecvError::Empty) => {}
                Err(mpsc::TryRecvError::Disconnected) => self.pending = None,
            }
        }
        let (key, reference) = self.reference.as_ref()?;
        let scored = self
            .last
            .as_ref()
            .is_some_and(|(k, c, _)| k == key && c == config);
        (!scored).then(|| (key.clone(), reference.clone()))
    }

    pub fn busy(&self) -> bool {
        self.pending.is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use texmap::surface::{SurfaceParams, SurfaceTechnique};

    fn config(max_steps: u32) -> Config {
        Config {
            surface: SurfaceTechnique::POM,
            preset: None,
            params: SurfaceParams {
                max_steps,
                ..Default::default()
            },
            shadow: None,
        }
    }

    #[test]
    fn a_changed_parameter_is_scored_again_against_the_same_reference() {
        let key = Key {
            camera: Camera::default(),
            light: Light::default_sun(),
            size: (4, 4),
            scene_id: 0,
        };
        let mut live = LiveError {
            reference: Some((key.clone(), Arc::new(vec![None; 16]))),
            ..Default::default()
        };
        let (a, b) = (config(32), config(64));
        assert_eq!(a.label(), b.label(), "the label leaves out parameters");
        let (k, _) = live.unscored(&a).expect("nothing scored yet");
        assert_eq!(k, key);
        live.last = Some((k, a.clone(), ShadowRow::default()));
        assert!(live.unscored(&a).is_none(), "scored already");
        assert!(
            live.unscored(&b).is_some(),
            "another parameter: score again"
        );
        // A new view (another scene here) waits for its own reference.
        live.reference.as_mut().unwrap().0.scene_id = 1;
        assert!(live.unscored(&a).is_some());
    }
}
