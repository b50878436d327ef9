//! Pipeline helpers: the shading variants every fur and surface pipeline is specialised for,
//! lazily built per variant, and the pipeline shapes the fur passes share.

use std::sync::OnceLock;

/// Which shading a fur or surface pipeline is specialised for (the `override` constants of
/// common.wgsl): software rasterisers pay for both sides of a branch on a uniform, so each
/// combination is its own pipeline and a frame draws with the one it needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShadeVariant {
    /// The 2002 lighting (Kajiya-Kay) instead of the two-lobe model.
    pub kajiya_kay: bool,
    /// Shadows from the deep opacity map instead of the hashed casters' map.
    pub deep_shadows: bool,
}

impl ShadeVariant {
    /// Every variant, in [`ShadeVariant::index`] order.
    pub const ALL: [ShadeVariant; 4] = [
        ShadeVariant::new(false, false),
        ShadeVariant::new(false, true),
        ShadeVariant::new(true, false),
        ShadeVariant::new(true, true),
    ];

    /// The variant of these choices.
    pub const fn new(kajiya_kay: bool, deep_shadows: bool) -> ShadeVariant {
        ShadeVariant {
            kajiya_kay,
            deep_shadows,
        }
    }

    /// Position in [`ShadeVariant::ALL`].
    pub fn index(self) -> usize {
        usize::from(self.kajiya_kay) * 2 + usize::from(self.deep_shadows)
    }

    /// The pipeline constants that select it.
    pub fn constants(self) -> [(&'static str, f64); 2] {
        [
            ("KAJIYA_KAY", f64::from(u8::from(self.kajiya_kay))),
            ("DEEP_SHADOWS", f64::from(u8::from(self.deep_shadows))),
        ]
    }
}

/// A pipeline per [`ShadeVariant`], each made the first time a frame asks for it (a renderer
/// that never draws the 2002 look never compiles it; the software drivers take a while per
/// pipeline).
pub struct Variants<P = wgpu::RenderPipeline> {
    make: Box<dyn Fn(ShadeVariant) -> P + Send + Sync>,
    made: [OnceLock<P>; 4],
}

impl<P> std::fmt::Debug for Variants<P> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let made: Vec<_> = (ShadeVariant::ALL.iter())
            .filter(|v| self.made[v.index()].get().is_some())
            .collect();
        f.debug_struct("Variants").field("made", &made).finish()
    }
}

impl<P> Variants<P> {
    /// Variants made by `make` when first asked for.
    pub fn new(make: impl Fn(ShadeVariant) -> P + Send + Sync + 'static) -> Variants<P> {
        Variants {
            make: Box::new(make),
            made: Default::default(),
        }
    }

    /// The pipeline of `variant`, made now if it was not yet.
    pub fn get(&self, variant: ShadeVariant) -> &P {
        self.made[variant.index()].get_or_init(|| (self.make)(variant))
    }
}
