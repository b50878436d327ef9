//! The suite's scenes, by name. [`SCENES`] lists them in the order they are timed (the order
//! of the report's `scenes`); each has a stable name (the key that the derived figures and
//! other programs look it up by, with [`find`]) and a description, and says how it is drawn.
//! A scene's title, the report's `name`, may hold figures of the run (the level of detail's
//! rate, the strand count): the name does not.

use crate::HERD;

/// How a fur scene is lit and shadowed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Lighting {
    /// Kajiya-Kay with root darkening (the 2002 look) instead of the two-lobe model.
    pub kajiya_kay: bool,
    /// Fur shadows through the deep opacity map (else hashed casters in the shadow map).
    pub deep: bool,
}

impl Lighting {
    /// Everything this version draws: the two-lobe model, coat occlusion, deep opacity shadows.
    pub const FULL: Lighting = Lighting {
        kajiya_kay: false,
        deep: true,
    };
    /// The 2002 look: Kajiya-Kay, root darkening, hashed shell casters.
    pub const Y2002: Lighting = Lighting {
        kajiya_kay: true,
        deep: false,
    };
    /// The two-lobe model with hashed shell casters.
    pub const TWO_LOBE_HASHED: Lighting = Lighting {
        kajiya_kay: false,
        deep: false,
    };
}

/// The shells of a scene's fur look.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shells {
    /// This many.
    Count(u32),
    /// The level-of-detail look: 64 shells where the run's level of detail is on, 16 where it
    /// is off.
    LodLook,
}

/// A scene's fur look, as it differs from the preset's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Look {
    /// Shells of the look.
    pub shells: Shells,
    /// The level of detail, as a share of the run's rate (`lod_shells_per_pixel`): 0 draws
    /// every shell.
    pub lod: f32,
    /// Ray-marched fur instead of shells; `None`: as the preset says.
    pub raymarch: Option<bool>,
}

impl Look {
    /// `n` shells, every one drawn, the preset's choice of ray marching.
    pub const fn shells(n: u32) -> Look {
        Look {
            shells: Shells::Count(n),
            lod: 0.0,
            raymarch: None,
        }
    }

    /// `n` shells, every one drawn, not ray-marched.
    pub const fn shells_only(n: u32) -> Look {
        Look {
            raymarch: Some(false),
            ..Look::shells(n)
        }
    }

    /// The level-of-detail look at `lod` times the run's rate, not ray-marched.
    pub const fn lod(shells: Shells, lod: f32) -> Look {
        Look {
            shells,
            lod,
            raymarch: Some(false),
        }
    }

    /// The fixed shell count, where the look has one.
    pub fn shell_count(&self) -> Option<u32> {
        match self.shells {
            Shells::Count(n) => Some(n),
            Shells::LodLook => None,
        }
    }

    /// (shells, shells a pixel) of the look in a run whose level of detail draws `lod_rate`
    /// shells a pixel of fur length (0: off).
    pub fn resolve(&self, lod_rate: f32) -> (u32, f32) {
        let shells = match self.shells {
            Shells::Count(n) => n,
            Shells::LodLook if lod_rate > 0.0 => 64,
            Shells::LodLook => 16,
        };
        (shells, self.lod * lod_rate)
    }
}

/// Where the camera is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum View {
    /// The framing of the subject, as it is.
    Framing,
    /// The framing zoomed by this factor (`Camera::zoomed`: 3 close up, 0.3 far away).
    Zoomed(f32),
}

/// A frame of the character on the street.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Street {
    /// The character's fur drawn.
    pub fur: bool,
    /// Drawn the 2002 way (`LegacyRenderer`: re-skinned per shell).
    pub legacy: bool,
    /// Fins drawn.
    pub fins: bool,
    /// The lighting and shadows.
    pub lighting: Lighting,
    /// The fur look.
    pub look: Look,
    /// The camera.
    pub view: View,
    /// Creatures drawn on the herd's street, the subject included; 0: the subject alone on the
    /// usual stage.
    pub herd: usize,
    /// The fur moves (inertia from the walk, gravity and a gusty breeze).
    pub dynamics: bool,
    /// Strands drawn (the hybrid: faded in as the fur's size on screen says).
    pub strands: bool,
    /// The subject wears a full groom (every map, 512x512: the suite's `bench_groom`)
    /// instead of the neutral one.
    pub groomed: bool,
}

impl Street {
    /// The frame most scenes vary: the character with 16 shells, fins and this version's
    /// lighting and shadows.
    pub const FUR: Street = Street {
        fur: true,
        legacy: false,
        fins: true,
        lighting: Lighting::FULL,
        look: Look::shells(16),
        view: View::Framing,
        herd: 0,
        dynamics: false,
        strands: false,
        groomed: false,
    };
}

/// How a scene is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Draw {
    /// The character on the street.
    Street(Street),
    /// The fill probe: `layers` blended full-screen layers.
    Probe {
        /// Full-screen layers blended.
        layers: u32,
    },
}

/// How a scene's title is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Title {
    /// As it stands.
    Fixed(&'static str),
    /// The level-of-detail look's: "fur: N-shell look, LOD R shells/px + fins" (", no fins"
    /// without fins; "LOD off" at no level of detail).
    Lod,
    /// The level-of-detail look's, then ", " and this.
    LodAt(&'static str),
    /// "herd: N creatures, " and the level-of-detail look's without its "fur: ".
    Herd,
    /// "fur: hybrid, N strands, " and this.
    Hybrid(&'static str),
    /// "fill probe: N blended full-screen layers".
    Probe,
}

/// What the derived figures take a scene as.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// A scene of its own.
    Single,
    /// The shell sweep (the time per shell is fitted over it).
    ShellSweep,
    /// The level-of-detail scenes (the report's `lod`).
    Lod,
    /// The herd scenes (the report's `herd`).
    Herd,
}

/// One scene of the suite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scene {
    /// The stable name: what the derived figures look it up by.
    pub name: &'static str,
    /// What the scene is, and what it is there for.
    pub description: &'static str,
    /// How its title is written.
    pub title: Title,
    /// The message beside the progress bar once it is timed.
    pub stage: &'static str,
    /// What the derived figures take it as.
    pub group: Group,
    /// Its still at the reference time is scored against the reference frame (FLIP).
    pub scored: bool,
    /// One of the scenes at the usual distance that the headline, the speed-up at equal
    /// quality, picks from.
    pub headline: bool,
    /// How it is drawn.
    pub draw: Draw,
}

impl Scene {
    const fn new(
        name: &'static str,
        stage: &'static str,
        title: Title,
        description: &'static str,
        draw: Draw,
    ) -> Scene {
        Scene {
            name,
            description,
            title,
            stage,
            group: Group::Single,
            scored: false,
            headline: false,
            draw,
        }
    }

    const fn scored(self) -> Scene {
        Scene {
            scored: true,
            ..self
        }
    }

    const fn headline(self) -> Scene {
        Scene {
            headline: true,
            ..self
        }
    }

    const fn group(self, group: Group) -> Scene {
        Scene { group, ..self }
    }

    /// The street frame, for the scenes that draw one.
    pub fn street(&self) -> Option<&Street> {
        match &self.draw {
            Draw::Street(s) => Some(s),
            Draw::Probe { .. } => None,
        }
    }

    /// The scene's title in a run whose level of detail draws `lod_rate` shells a pixel (0:
    /// off) and whose strand scenes grow `strands` strands.
    pub fn title(&self, lod_rate: f32, strands: u32) -> String {
        let lod = || {
            let Some(s) = self.street() else {
                return String::new();
            };
            let (shells, rate) = s.look.resolve(lod_rate);
            let name = if rate > 0.0 {
                format!("fur: {shells}-shell look, LOD {rate} shells/px + fins")
            } else {
                format!("fur: {shells}-shell look, LOD off + fins")
            };
            if s.fins {
                name
            } else {
                name.replace(" + fins", ", no fins")
            }
        };
        match self.title {
            Title::Fixed(t) => t.to_owned(),
            Title::Lod => lod(),
            Title::LodAt(label) => format!("{}, {label}", lod()),
            Title::Herd => {
                let n = self.street().map_or(0, |s| s.herd);
                let what = if n == 1 { "creature" } else { "creatures" };
                format!("herd: {n} {what}, {}", &lod()[5..])
            }
            Title::Hybrid(label) => format!("fur: hybrid, {strands} strands, {label}"),
            Title::Probe => match self.draw {
                Draw::Probe { layers } => {
                    format!("fill probe: {layers} blended full-screen layers")
                }
                Draw::Street(_) => String::new(),
            },
        }
    }
}

/// The scene named `name`.
pub fn find(name: &str) -> Option<&'static Scene> {
    SCENES.iter().find(|s| s.name == name)
}

const FUR: Street = Street::FUR;
const LOD: Look = Look::lod(Shells::LodLook, 1.0);

/// Every scene, in the order timed.
pub static SCENES: &[Scene] = &[
    Scene::new(
        "fur",
        "fur16",
        Title::Fixed("fur: 16 shells + fins + shadows"),
        "Scene (1): the character skinned once with 16 instanced shells, fins, the two-lobe \
         lighting and deep opacity shadows; the fill efficiency's scene.",
        Draw::Street(FUR),
    )
    .scored(),
    Scene::new(
        "no_fur",
        "nofur",
        Title::Fixed("no fur"),
        "Scene (2): the same frame without fur: the baseline of the fur's overhead.",
        Draw::Street(Street { fur: false, ..FUR }),
    ),
    Scene::new(
        "legacy_2002",
        "legacy",
        Title::Fixed("fur the 2002 way: 16 shells, re-skinned per shell"),
        "The fur as the 2002 renderer drew it: every shell a draw call that re-skins the mesh, \
         no fins, Kajiya-Kay lighting, hashed shadows (its shadow map is drawn without \
         re-skinning, so its time is an underestimate and the speed-up over it conservative).",
        Draw::Street(Street {
            legacy: true,
            fins: false,
            lighting: Lighting::Y2002,
            ..FUR
        }),
    )
    .scored(),
    Scene::new(
        "fur_no_fins",
        "nofins",
        Title::Fixed("fur: 16 shells, no fins (the 2002 way's work)"),
        "The 2002 way's work (16 shells, no fins, its lighting and shadows) skinned once and \
         instanced: the speed-up over the 2002 way.",
        Draw::Street(Street {
            fins: false,
            lighting: Lighting::Y2002,
            ..FUR
        }),
    )
    .scored(),
    Scene::new(
        "kajiya_kay_hashed",
        "kajiya-kay",
        Title::Fixed("fur: 16 shells + fins, 2002 lighting, hashed shadows"),
        "16 shells and fins with the 2002 lighting (Kajiya-Kay, root darkening) and hashed \
         shadows: the base of the lighting's cost.",
        Draw::Street(Street {
            lighting: Lighting::Y2002,
            ..FUR
        }),
    )
    .scored(),
    Scene::new(
        "two_lobe_hashed",
        "two-lobe",
        Title::Fixed("fur: 16 shells + fins, two-lobe, hashed shadows"),
        "16 shells and fins with the two-lobe lighting and hashed shadows: what the hair model \
         adds, and the base of the deep opacity map's cost.",
        Draw::Street(Street {
            lighting: Lighting::TWO_LOBE_HASHED,
            ..FUR
        }),
    )
    .scored(),
    Scene::new(
        "shells_8",
        "shells",
        Title::Fixed("fur: 8 shells + fins"),
        "The shell sweep at 8 shells, fins and this version's lighting.",
        Draw::Street(Street {
            look: Look::shells(8),
            ..FUR
        }),
    )
    .scored()
    .headline()
    .group(Group::ShellSweep),
    Scene::new(
        "shells_16",
        "shells",
        Title::Fixed("fur: 16 shells + fins"),
        "The shell sweep at 16 shells: the two-lobe, deep-shadowed 16-shell frame the lighting \
         figures compare.",
        Draw::Street(FUR),
    )
    .scored()
    .headline()
    .group(Group::ShellSweep),
    Scene::new(
        "shells_32",
        "shells",
        Title::Fixed("fur: 32 shells + fins"),
        "The shell sweep at 32 shells.",
        Draw::Street(Street {
            look: Look::shells(32),
            ..FUR
        }),
    )
    .scored()
    .headline()
    .group(Group::ShellSweep),
    Scene::new(
        "shells_64",
        "shells",
        Title::Fixed("fur: 64 shells + fins"),
        "The shell sweep at 64 shells, the reference frame's own count (not a headline \
         candidate).",
        Draw::Street(Street {
            look: Look::shells(64),
            ..FUR
        }),
    )
    .scored()
    .group(Group::ShellSweep),
    Scene::new(
        "raymarch",
        "raymarch",
        Title::Fixed("fur: ray-marched + fins"),
        "The fur ray-marched through the fur layer (no shell slicing), fins kept.",
        Draw::Street(Street {
            look: Look {
                raymarch: Some(true),
                ..Look::shells(16)
            },
            ..FUR
        }),
    )
    .scored()
    .headline(),
    Scene::new(
        "lod_16",
        "lod",
        Title::Lod,
        "The 16-shell look drawing as many shells as the fur's length on screen asks for.",
        Draw::Street(Street {
            look: Look::lod(Shells::Count(16), 1.0),
            ..FUR
        }),
    )
    .scored()
    .headline()
    .group(Group::Lod),
    Scene::new(
        "lod_64",
        "lod",
        Title::Lod,
        "The 64-shell look (16 with the level of detail off) at the run's rate.",
        Draw::Street(Street { look: LOD, ..FUR }),
    )
    .scored()
    .headline()
    .group(Group::Lod),
    Scene::new(
        "lod_64_half_rate",
        "lod",
        Title::Lod,
        "The 64-shell look at half the rate.",
        Draw::Street(Street {
            look: Look::lod(Shells::LodLook, 0.5),
            ..FUR
        }),
    )
    .scored()
    .headline()
    .group(Group::Lod),
    Scene::new(
        "lod_64_quarter_rate",
        "lod",
        Title::Lod,
        "The 64-shell look at a quarter of the rate (two shells at the usual distance).",
        Draw::Street(Street {
            look: Look::lod(Shells::LodLook, 0.25),
            ..FUR
        }),
    )
    .scored()
    .headline()
    .group(Group::Lod),
    Scene::new(
        "lod_64_half_rate_no_fins",
        "lod",
        Title::Lod,
        "The 64-shell look at half the rate without fins, as the 2002 way draws.",
        Draw::Street(Street {
            fins: false,
            look: Look::lod(Shells::LodLook, 0.5),
            ..FUR
        }),
    )
    .scored()
    .headline()
    .group(Group::Lod),
    Scene::new(
        "lod_64_quarter_rate_no_fins",
        "lod",
        Title::Lod,
        "The 64-shell look at a quarter of the rate without fins.",
        Draw::Street(Street {
            fins: false,
            look: Look::lod(Shells::LodLook, 0.25),
            ..FUR
        }),
    )
    .scored()
    .headline()
    .group(Group::Lod),
    Scene::new(
        "lod_64_close",
        "lod",
        Title::LodAt("close up (zoom 3)"),
        "The 64-shell look at the run's rate close up (timed only).",
        Draw::Street(Street {
            look: LOD,
            view: View::Zoomed(3.0),
            ..FUR
        }),
    )
    .group(Group::Lod),
    Scene::new(
        "lod_64_far",
        "lod",
        Title::LodAt("far (zoom 0.3)"),
        "The 64-shell look at the run's rate far away (timed only).",
        Draw::Street(Street {
            look: LOD,
            view: View::Zoomed(0.3),
            ..FUR
        }),
    )
    .group(Group::Lod),
    Scene::new(
        "herd_1",
        "herd",
        Title::Herd,
        "The level-of-detail look on the subject alone, on the herd's street (culled, one \
         shadow box for all the herd scenes).",
        Draw::Street(Street {
            look: LOD,
            herd: 1,
            ..FUR
        }),
    )
    .group(Group::Herd),
    Scene::new(
        "herd_10",
        "herd",
        Title::Herd,
        "The subject and the nearest 9 of the herd.",
        Draw::Street(Street {
            look: LOD,
            herd: 10,
            ..FUR
        }),
    )
    .group(Group::Herd),
    Scene::new(
        "herd_50",
        "herd",
        Title::Herd,
        "The whole herd: the subject and 49 more.",
        Draw::Street(Street {
            look: LOD,
            herd: HERD,
            ..FUR
        }),
    )
    .group(Group::Herd),
    Scene::new(
        "dynamics",
        "dynamics",
        Title::Fixed("fur: 16 shells + fins + dynamics (wind)"),
        "The 16-shell frame with the fur moving: inertia from the walk, gravity and a gusty \
         breeze (not scored: the reference is still).",
        Draw::Street(Street {
            look: Look::shells_only(16),
            dynamics: true,
            ..FUR
        }),
    ),
    Scene::new(
        "hybrid_close",
        "strands",
        Title::Hybrid("close up (zoom 3)"),
        "Strands over shells and fins close up, where strands show everywhere.",
        Draw::Street(Street {
            look: Look::shells_only(16),
            view: View::Zoomed(3.0),
            strands: true,
            ..FUR
        }),
    ),
    Scene::new(
        "shells_close",
        "strands",
        Title::Fixed("fur: shells + fins, close up (zoom 3)"),
        "Shells and fins alone close up: the hybrid's baseline there.",
        Draw::Street(Street {
            look: Look::shells_only(16),
            view: View::Zoomed(3.0),
            ..FUR
        }),
    ),
    Scene::new(
        "hybrid_mid",
        "strands",
        Title::Hybrid("mid distance"),
        "The hybrid at the usual distance: strands faded in as the fur's size says.",
        Draw::Street(Street {
            look: Look::shells_only(16),
            view: View::Zoomed(1.0),
            strands: true,
            ..FUR
        }),
    ),
    Scene::new(
        "shells_mid",
        "strands",
        Title::Fixed("fur: shells + fins, mid distance"),
        "Shells and fins alone at the usual distance.",
        Draw::Street(Street {
            look: Look::shells_only(16),
            view: View::Zoomed(1.0),
            ..FUR
        }),
    ),
    Scene::new(
        "hybrid_far",
        "strands",
        Title::Hybrid("far (zoom 0.3)"),
        "The hybrid far away, where it draws no strands.",
        Draw::Street(Street {
            look: Look::shells_only(16),
            view: View::Zoomed(0.3),
            strands: true,
            ..FUR
        }),
    ),
    Scene::new(
        "shells_far",
        "strands",
        Title::Fixed("fur: shells + fins, far (zoom 0.3)"),
        "Shells and fins alone far away.",
        Draw::Street(Street {
            look: Look::shells_only(16),
            view: View::Zoomed(0.3),
            ..FUR
        }),
    ),
    Scene::new(
        "fur_groomed",
        "groomed",
        Title::Fixed("fur: 16 shells + fins + shadows, groomed (5 maps, 512x512)"),
        "Scene (1) with a full groom: length, density, direction, clump and colour maps of \
         512x512 sampled by every technique (against the neutral 1x1 groom of scene (1)): what \
         grooming costs a frame.",
        Draw::Street(Street {
            groomed: true,
            ..FUR
        }),
    ),
    Scene::new(
        "fill_probe",
        "probe",
        Title::Probe,
        "16 full-screen blended layers, the same count of blended layers as the fur: the \
         blended fill rate the fill efficiency is measured against.",
        Draw::Probe { layers: 16 },
    ),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_lower_case_keys() {
        for (i, s) in SCENES.iter().enumerate() {
            assert!(
                !s.name.is_empty()
                    && (s.name.chars())
                        .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_'),
                "{:?}",
                s.name
            );
            assert!(!s.description.is_empty(), "{}", s.name);
            assert_eq!(
                SCENES.iter().position(|t| t.name == s.name),
                Some(i),
                "{} twice",
                s.name
            );
            assert_eq!(find(s.name).map(|t| t.name), Some(s.name));
        }
        assert!(find("no_such_scene").is_none());
    }

    #[test]
    fn titles_are_those_of_the_report() {
        let titles: Vec<String> = SCENES.iter().map(|s| s.title(1.0, 20_000)).collect();
        let at = |name: &str| &titles[SCENES.iter().position(|s| s.name == name).unwrap()];
        assert_eq!(at("fur"), "fur: 16 shells + fins + shadows");
        assert_eq!(at("lod_16"), "fur: 16-shell look, LOD 1 shells/px + fins");
        assert_eq!(
            at("lod_64_half_rate"),
            "fur: 64-shell look, LOD 0.5 shells/px + fins"
        );
        assert_eq!(
            at("lod_64_quarter_rate_no_fins"),
            "fur: 64-shell look, LOD 0.25 shells/px, no fins"
        );
        assert_eq!(
            at("lod_64_far"),
            "fur: 64-shell look, LOD 1 shells/px + fins, far (zoom 0.3)"
        );
        assert_eq!(
            at("herd_1"),
            "herd: 1 creature, 64-shell look, LOD 1 shells/px + fins"
        );
        assert_eq!(
            at("herd_50"),
            "herd: 50 creatures, 64-shell look, LOD 1 shells/px + fins"
        );
        assert_eq!(at("hybrid_mid"), "fur: hybrid, 20000 strands, mid distance");
        assert_eq!(
            at("fill_probe"),
            "fill probe: 16 blended full-screen layers"
        );
        // With the level of detail off, the level-of-detail look is the 16-shell one.
        assert_eq!(
            find("lod_64_half_rate").unwrap().title(0.0, 1),
            "fur: 16-shell look, LOD off + fins"
        );
        // Titles are unique where the level of detail is on.
        for (i, t) in titles.iter().enumerate() {
            assert_eq!(titles.iter().position(|u| u == t), Some(i), "{t}");
        }
    }

    #[test]
    fn the_table_is_the_suite() {
        // The report's scenes: the CLI's tests read them in this order.
        assert_eq!(SCENES.len(), 31);
        assert_eq!(
            find("herd_50").and_then(|s| s.street()).map(|s| s.herd),
            Some(HERD)
        );
        let scored: Vec<usize> = (SCENES.iter().enumerate())
            .filter(|(_, s)| s.scored)
            .map(|(i, _)| i)
            .collect();
        assert_eq!(
            scored,
            [0, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16]
        );
        // Only fur scenes are scored, and only those at the usual distance.
        for s in SCENES.iter().filter(|s| s.scored || s.headline) {
            let street = s.street().expect("a street scene");
            assert!(street.fur && street.view == View::Framing && street.herd == 0);
            assert!(!street.dynamics && !street.strands, "{}", s.name);
        }
        let sweep: Vec<u32> = (SCENES.iter())
            .filter(|s| s.group == Group::ShellSweep)
            .filter_map(|s| s.street()?.look.shell_count())
            .collect();
        assert_eq!(sweep, [8, 16, 32, 64]);
        assert_eq!(
            SCENES
                .iter()
                .filter(|s| s.group == Group::ShellSweep)
                .count(),
            4,
            "every swept scene has a shell count"
        );
        // The simulation runs in one scene only; the strands only after it.
        let moving: Vec<&str> = (SCENES.iter())
            .filter(|s| s.street().is_some_and(|t| t.dynamics))
            .map(|s| s.name)
            .collect();
        assert_eq!(moving, ["dynamics"]);
    }
}
