//! Whether a lab program fits shadelab's pipeline and its two stages fit each other. wgpu
//! would refuse a misfit too, but with a message about pipelines; this says what the
//! student wrote wrong, in the student's words (locations, names, types).

use naga::{AddressSpace, Binding, Module, Scalar, ScalarKind, Span, TypeInner, VectorSize};

use super::stage::Stage;

/// One vertex input a lab vertex shader may declare: all `vec3`, in world space except the
/// object-space `position_in_object` and `n_in_object`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct VertexInput {
    /// Its `layout(location = ...)` in the vertex shader.
    pub location: u32,
    /// The name error messages and the built-in twins give it (a student may declare it
    /// under any name).
    pub name: &'static str,
    /// What it holds, in words, for error messages.
    pub meaning: &'static str,
}

/// The vertex inputs, by location (the renderer's lab vertex buffers hold all six per
/// triangle corner).
pub const VERTEX_INPUTS: [VertexInput; 6] = [
    VertexInput {
        location: 0,
        name: "position_in_world",
        meaning: "the vertex",
    },
    VertexInput {
        location: 1,
        name: "n_in_world",
        meaning: "its vertex normal (the average of the faces around it)",
    },
    VertexInput {
        location: 2,
        name: "centroid_in_world",
        meaning: "its polygon's centroid",
    },
    VertexInput {
        location: 3,
        name: "face_n_in_world",
        meaning: "its polygon's face normal",
    },
    VertexInput {
        location: 4,
        name: "position_in_object",
        meaning: "the vertex before the scene's [mesh] scale (u.world_from_object)",
    },
    VertexInput {
        location: 5,
        name: "n_in_object",
        meaning: "its vertex normal before the scale",
    },
];

/// What does not fit, and where.
pub(super) struct Mismatch {
    pub stage: Stage,
    pub span: Span,
    pub message: String,
}

/// One `in` or `out` of an entry point: location, interpolation, type, GLSL name.
#[derive(Clone, Debug)]
struct Varying {
    location: u32,
    interpolation: Option<naga::Interpolation>,
    inner: TypeInner,
    name: Option<String>,
}

/// The located varyings of an entry point's arguments (`inputs`) or its result.
fn varyings(module: &Module, inputs: bool) -> Vec<Varying> {
    let Some(entry) = module.entry_points.first() else {
        return Vec::new();
    };
    let mut found = Vec::new();
    let mut add =
        |binding: &Option<Binding>, ty: naga::Handle<naga::Type>, name: &Option<String>| {
            let inner = &module.types[ty].inner;
            match (binding, inner) {
                (
                    Some(Binding::Location {
                        location,
                        interpolation,
                        ..
                    }),
                    _,
                ) => found.push(Varying {
                    location: *location,
                    interpolation: *interpolation,
                    inner: inner.clone(),
                    name: name.clone(),
                }),
                (None, TypeInner::Struct { members, .. }) => {
                    for member in members {
                        if let Some(Binding::Location {
                            location,
                            interpolation,
                            ..
                        }) = &member.binding
                        {
                            found.push(Varying {
                                location: *location,
                                interpolation: *interpolation,
                                inner: module.types[member.ty].inner.clone(),
                                name: member.name.clone(),
                            });
                        }
                    }
                }
                _ => {}
            }
        };
    if inputs {
        for argument in &entry.function.arguments {
            add(&argument.binding, argument.ty, &argument.name);
        }
    } else if let Some(result) = &entry.function.result {
        add(&result.binding, result.ty, &None);
    }
    found
}

/// The span of the global `name` (the front end keeps one per `in`/`out`), for the line.
fn span_of(module: &Module, name: Option<&str>) -> Span {
    name.and_then(|name| {
        module
            .global_variables
            .iter()
            .find(|(_, g)| g.name.as_deref() == Some(name))
            .map(|(h, _)| module.global_variables.get_span(h))
    })
    .unwrap_or(Span::UNDEFINED)
}

fn type_name(inner: &TypeInner) -> String {
    match inner {
        TypeInner::Scalar(s) => scalar_name(*s).into(),
        TypeInner::Vector { size, scalar } => {
            let prefix = match scalar.kind {
                ScalarKind::Float => "",
                ScalarKind::Sint => "i",
                ScalarKind::Uint => "u",
                ScalarKind::Bool => "b",
                _ => "?",
            };
            format!("{prefix}vec{}", *size as u8)
        }
        TypeInner::Matrix { columns, rows, .. } => format!("mat{}x{}", *columns as u8, *rows as u8),
        _ => "a structure or array".into(),
    }
}

fn scalar_name(scalar: Scalar) -> &'static str {
    match scalar.kind {
        ScalarKind::Float => "float",
        ScalarKind::Sint => "int",
        ScalarKind::Uint => "uint",
        ScalarKind::Bool => "bool",
        _ => "a scalar",
    }
}

const VEC3: TypeInner = TypeInner::Vector {
    size: VectorSize::Tri,
    scalar: Scalar::F32,
};
const VEC4: TypeInner = TypeInner::Vector {
    size: VectorSize::Quad,
    scalar: Scalar::F32,
};

fn interpolation_name(interpolation: Option<naga::Interpolation>) -> &'static str {
    match interpolation {
        Some(naga::Interpolation::Flat) => "flat",
        Some(naga::Interpolation::Linear) => "noperspective",
        _ => "smooth (perspective-correct)",
    }
}

/// Checks the program; returns the vertex inputs it reads.
pub(super) fn check(vertex: &Module, fragment: &Module) -> Result<Vec<VertexInput>, Mismatch> {
    for (stage, module) in [(Stage::Vertex, vertex), (Stage::Fragment, fragment)] {
        check_resources(stage, module)?;
    }
    let inputs = check_vertex_inputs(vertex)?;
    let outputs = varyings(vertex, false);
    for input in varyings(fragment, true) {
        let span = span_of(fragment, input.name.as_deref());
        let name = input.name.as_deref().unwrap_or("an input");
        let Some(output) = outputs.iter().find(|o| o.location == input.location) else {
            return Err(Mismatch {
                stage: Stage::Fragment,
                span,
                message: format!(
                    "`{name}` reads location {}, which the vertex shader does not write (declare `layout(location = {}) out {} ...` there)",
                    input.location,
                    input.location,
                    type_name(&input.inner)
                ),
            });
        };
        if output.inner != input.inner {
            return Err(Mismatch {
                stage: Stage::Fragment,
                span,
                message: format!(
                    "`{name}` at location {} is a {}, but the vertex shader writes a {} there",
                    input.location,
                    type_name(&input.inner),
                    type_name(&output.inner)
                ),
            });
        }
        let (a, b) = (
            interpolation_name(output.interpolation),
            interpolation_name(input.interpolation),
        );
        if a != b {
            return Err(Mismatch {
                stage: Stage::Fragment,
                span,
                message: format!(
                    "`{name}` at location {} is {b} here but {a} in the vertex shader: both stages must use the same qualifier",
                    input.location
                ),
            });
        }
    }
    check_color_output(fragment)?;
    Ok(inputs)
}

/// Only the uniform block of shadelab.glsl is bound; nothing else exists to bind.
fn check_resources(stage: Stage, module: &Module) -> Result<(), Mismatch> {
    for (handle, global) in module.global_variables.iter() {
        let bound = matches!(
            global.space,
            AddressSpace::Uniform
                | AddressSpace::Storage { .. }
                | AddressSpace::Handle
                | AddressSpace::Immediate
        ) || global.binding.is_some();
        if !bound {
            continue;
        }
        let is_frame = global.space == AddressSpace::Uniform
            && global.name.as_deref() == Some("u")
            && global
                .binding
                .as_ref()
                .is_some_and(|b| b.group == 0 && b.binding == 0);
        if !is_frame {
            let name = global.name.as_deref().unwrap_or("a resource");
            let place = global.binding.as_ref().map_or(String::new(), |b| {
                format!(" at set {}, binding {}", b.group, b.binding)
            });
            return Err(Mismatch {
                stage,
                span: module.global_variables.get_span(handle),
                message: format!(
                    "`{name}`{place} does not exist in shadelab: a shader gets one uniform block, `u` (declared for you in shadelab.glsl: camera, lights, material), and no textures or buffers"
                ),
            });
        }
    }
    Ok(())
}

fn check_vertex_inputs(vertex: &Module) -> Result<Vec<VertexInput>, Mismatch> {
    let mut used = Vec::new();
    let list = VERTEX_INPUTS
        .iter()
        .map(|i| format!("{} {}", i.location, i.name))
        .collect::<Vec<_>>()
        .join(", ");
    for input in varyings(vertex, true) {
        let span = span_of(vertex, input.name.as_deref());
        let name = input.name.as_deref().unwrap_or("an input");
        let Some(known) = VERTEX_INPUTS.iter().find(|i| i.location == input.location) else {
            return Err(Mismatch {
                stage: Stage::Vertex,
                span,
                message: format!(
                    "`{name}` reads location {}, which has no vertex data: the inputs are {list} (each a vec3)",
                    input.location
                ),
            });
        };
        if input.inner != VEC3 {
            return Err(Mismatch {
                stage: Stage::Vertex,
                span,
                message: format!(
                    "`{name}` at location {} is a {}, but {} ({}) is a vec3",
                    input.location,
                    type_name(&input.inner),
                    known.name,
                    known.meaning
                ),
            });
        }
        used.push(*known);
    }
    Ok(used)
}

fn check_color_output(fragment: &Module) -> Result<(), Mismatch> {
    let outputs = varyings(fragment, false);
    let Some(color) = outputs.iter().find(|o| o.location == 0) else {
        return Err(Mismatch {
            stage: Stage::Fragment,
            span: Span::UNDEFINED,
            message: "the shader writes no colour: declare `layout(location = 0) out vec4 frag_color;` and set it in main()".into(),
        });
    };
    if color.inner != VEC4 {
        return Err(Mismatch {
            stage: Stage::Fragment,
            span: span_of(fragment, color.name.as_deref()),
            message: format!(
                "the colour at location 0 is a {}; it must be a vec4 (red, green, blue, alpha)",
                type_name(&color.inner)
            ),
        });
    }
    if let Some(extra) = outputs.iter().find(|o| o.location != 0) {
        return Err(Mismatch {
            stage: Stage::Fragment,
            span: span_of(fragment, extra.name.as_deref()),
            message: format!(
                "location {} has no colour target: a fragment shader writes one colour, at location 0",
                extra.location
            ),
        });
    }
    Ok(())
}
