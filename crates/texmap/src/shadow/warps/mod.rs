//! Shadow-map warps as data. A warp is one module here: a
//! [`WarpDescriptor`] whose fit functions reshape a map's projection for
//! a directional light's maps (each split's) and for a point or spot
//! light's one map, or say that the warp does not apply there.
//! [`super::plan`] dispatches to them; where a fit degenerates (returns
//! `None`) the map keeps the unwarped fit.

use super::descriptor::ShadowDescriptor;
use super::frustum::LightFrustum;
use super::psm::PsmParams;
use crate::scene::{Aabb, Camera};
use glam::{Mat4, Vec3};

/// Declares the built-in warp modules and [`ALL`] in one list: adding a
/// warp is one name here.
macro_rules! warps {
    ($($module:ident :: $descriptor:ident),* $(,)?) => {
        $(pub mod $module;)*
        /// Every built-in warp, in the order names and reports list them.
        pub static ALL: &[&WarpDescriptor] = &[$(&$module::$descriptor),*];
    };
}

warps![psm::PSM, lispsm::LISPSM];

/// What a directional light's map is warped around: one split's slice
/// of the view and the focus bodies of the objects in it.
pub struct SunWarp<'a> {
    pub camera: &'a Camera,
    /// The light's rotation the unwarped map would use (its up axis along
    /// the view, Wimmer et al. 2004).
    pub world_to_light: Mat4,
    /// The way the light travels.
    pub direction: Vec3,
    /// World points whose hull holds every receiver of the slice: the
    /// objects' focus bodies.
    pub body: &'a [Vec3],
    /// The slice's eight world corners ([`super::focus::frustum_corners_world`]).
    pub slice: &'a [Vec3; 8],
    /// The scene's world box, padded.
    pub scene_bounds: &'a Aabb,
    /// The scene's box in `world_to_light`'s space, padded.
    pub scene_in_light: &'a Aabb,
    pub resolution: u32,
    pub psm: PsmParams,
}

/// What a point or spot light's one map is warped around: the view's
/// nearest split.
pub struct PunctualWarp<'a> {
    pub camera: &'a Camera,
    pub position: Vec3,
    /// World points whose hull holds every receiver the camera sees.
    pub body: &'a [Vec3],
    /// The view slice's eight world corners.
    pub slice: &'a [Vec3; 8],
    pub scene_bounds: &'a Aabb,
    pub resolution: u32,
    pub psm: PsmParams,
}

/// A warp's fit of a directional light's map; `None` where it degenerates.
pub type SunFit = fn(&SunWarp<'_>) -> Option<(LightFrustum, WarpOutcome)>;
/// A warp's fit of a point or spot light's map, drawn in a space of its own
/// and compared in that map's depth; `None` where it degenerates.
pub type PunctualFit = fn(&PunctualWarp<'_>) -> Option<(LightFrustum, WarpOutcome)>;

/// One warp of a shadow map's projection.
#[derive(Debug)]
pub struct WarpDescriptor {
    /// Its name, docs and parameters (`part.part` is
    /// [`super::descriptor::ShadowPart::Warp`]).
    pub part: ShadowDescriptor,
    /// Its fit under a directional light; `None`: it does not apply there.
    pub sun: Option<SunFit>,
    /// Its fit under a point or spot light; `None`: it does not apply
    /// there (the light keeps its own perspective maps).
    pub punctual: Option<PunctualFit>,
}

impl WarpDescriptor {
    pub fn name(&self) -> &'static str {
        self.part.about.name
    }

    /// The built-in warp named `name`.
    pub fn by_name(name: &str) -> Option<&'static WarpDescriptor> {
        ALL.iter().copied().find(|d| d.name() == name)
    }
}

/// What became of the warp a map asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WarpOutcome {
    /// None was asked for (or the map is stabilised).
    Unwarped,
    Lispsm,
    /// A perspective shadow map, with the light's post-perspective case.
    Psm(super::psm::LightCase),
    /// A warp described outside the crate, by name.
    Other(&'static str),
    /// The warp degenerated for this view and light; the map is the
    /// orthographic fit.
    FellBack,
}

/// The projection of a technique's maps: none (orthographic along a
/// directional light, the light's own perspective otherwise) or a warp.
#[derive(Clone, Copy, Default)]
pub struct ShadowWarp(Option<&'static WarpDescriptor>);

impl ShadowWarp {
    /// No warp.
    pub const NONE: ShadowWarp = ShadowWarp(None);
    /// Light-space perspective shadow maps (Wimmer et al. 2004).
    pub const LISPSM: ShadowWarp = ShadowWarp(Some(&lispsm::LISPSM));
    /// Perspective shadow maps (Stamminger & Drettakis 2002).
    pub const PSM: ShadowWarp = ShadowWarp(Some(&psm::PSM));

    /// The warp `d` (a warp described outside the crate, say).
    pub const fn of(d: &'static WarpDescriptor) -> ShadowWarp {
        ShadowWarp(Some(d))
    }

    pub fn descriptor(&self) -> Option<&'static WarpDescriptor> {
        self.0
    }

    pub fn is_none(&self) -> bool {
        self.0.is_none()
    }

    /// Its fit under a directional light, where it has one.
    pub fn sun_fit(&self) -> Option<SunFit> {
        self.0.and_then(|d| d.sun)
    }

    /// Its fit under a point or spot light, where it has one.
    pub fn punctual_fit(&self) -> Option<PunctualFit> {
        self.0.and_then(|d| d.punctual)
    }
}

impl PartialEq for ShadowWarp {
    fn eq(&self, other: &Self) -> bool {
        self.0.map(|d| d.name()) == other.0.map(|d| d.name())
    }
}

impl Eq for ShadowWarp {}

impl std::fmt::Debug for ShadowWarp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0 {
            Some(d) => write!(f, "ShadowWarp({})", d.name()),
            None => f.write_str("ShadowWarp(none)"),
        }
    }
}
