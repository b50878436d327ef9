//! Bounded reading of glTF accessors (glTF 2.0 §3.6.2) from loaded buffers.
//!
//! Every read first checks, with overflow-checked arithmetic, that the accessor's last element
//! ends inside its buffer view and the view inside its buffer (§3.6.2.4: offset + stride *
//! (count - 1) + element size <= view length); only then is memory allocated, so a hostile count
//! can never cause an allocation larger than the data actually present. Integer components are
//! converted to float with the §3.11 normalisation formulas when the accessor is `normalized`.
//! Sparse accessors (§3.6.2.3) are applied on top of the base values (the stored elements, or
//! zeros when the accessor has no buffer view), with the same checks. Reads go byte by byte
//! (`from_le_bytes` on copies), so an offset or stride that breaks §3.6.2.4's alignment rule is
//! read correctly rather than refused. What a read allocates is first taken from the import's
//! decode budget.

use gltf::json::accessor::{ComponentType as DataType, Type as Dimensions};
use gltf::json::validation::Checked;

use super::{Context, Problem};

/// What is wrong with an accessor.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum AccessorError {
    /// The accessor's `type` or `componentType` does not suit the use, or the index is past
    /// the end of `accessors`.
    #[error("accessor {accessor}: expected {expected}, found {actual}")]
    Type {
        /// The index in `accessors`.
        accessor: usize,
        /// What the use accepts, in words.
        expected: String,
        /// What the accessor has.
        actual: String,
    },
    /// The elements end past their buffer view, or the view past its buffer (then `count`,
    /// `element` and `stride` are 0 and `offset` is the view's).
    #[error(
        "accessor {accessor}: {count} elements of {element} bytes (stride {stride}) from offset {offset} need \
         {needed} bytes, but its buffer view/buffer has {available}"
    )]
    OutOfBounds {
        /// The index in `accessors`.
        accessor: usize,
        /// The accessor's `count`.
        count: usize,
        /// Bytes in one element.
        element: usize,
        /// Bytes from one element to the next.
        stride: usize,
        /// The accessor's `byteOffset` into its view.
        offset: usize,
        /// Bytes the elements need, from the start of the view (or buffer).
        needed: u64,
        /// Bytes the view (or buffer) has.
        available: u64,
    },
    /// The buffer view's `byteStride` is smaller than one element, so elements would overlap.
    #[error("accessor {accessor}: byte stride {stride} is smaller than the element size {element}")]
    Stride {
        /// The index in `accessors`.
        accessor: usize,
        /// The view's `byteStride`.
        stride: usize,
        /// Bytes in one element.
        element: usize,
    },
    /// The buffer view, or the buffer it names, is not among those loaded.
    #[error(
        "accessor {accessor}: buffer view {view} refers to buffer {buffer}, which was not loaded"
    )]
    Buffer {
        /// The index in `accessors`.
        accessor: usize,
        /// The index in `bufferViews`.
        view: usize,
        /// The index in `buffers`; `usize::MAX` when the view itself is missing.
        buffer: usize,
    },
    /// A float element read is NaN or infinite.
    #[error("accessor {accessor}: element {element} is not finite (NaN or infinity)")]
    NonFinite {
        /// The index in `accessors`.
        accessor: usize,
        /// The element's index.
        element: usize,
    },
    /// A count or offset too large for `usize`.
    #[error("accessor {accessor}: {what} {value} does not fit this machine's address space")]
    Size {
        /// The index in `accessors`.
        accessor: usize,
        /// The JSON property (`count`, `byteOffset`, `sparse.count`).
        what: &'static str,
        /// Its value.
        value: u64,
    },
    /// An enum property holds a value glTF does not define.
    #[error("accessor {accessor}: {what} is not a valid enum value")]
    Enum {
        /// The index in `accessors`.
        accessor: usize,
        /// The JSON property (`componentType`, `type`, `sparse.indices.componentType`).
        what: &'static str,
    },
    /// A sparse index names an element past the accessor's `count`.
    #[error("accessor {accessor}: sparse index {index} at {at} is out of range (count {count})")]
    SparseIndex {
        /// The index in `accessors`.
        accessor: usize,
        /// The position in `sparse.indices`.
        at: usize,
        /// The element index found there.
        index: u32,
        /// The accessor's `count`.
        count: usize,
    },
    /// The sparse indices or values end past their buffer view.
    #[error(
        "accessor {accessor}: {what}: {needed} bytes needed from offset {offset}, buffer view has {available}"
    )]
    SparseBounds {
        /// The index in `accessors`.
        accessor: usize,
        /// Which part: `sparse indices` or `sparse values`.
        what: &'static str,
        /// The part's `byteOffset` into its view.
        offset: usize,
        /// Bytes the part needs, from that offset.
        needed: u64,
        /// Bytes the view has.
        available: u64,
    },
}

fn component_size(t: DataType) -> usize {
    match t {
        DataType::I8 | DataType::U8 => 1,
        DataType::I16 | DataType::U16 => 2,
        DataType::U32 | DataType::F32 => 4,
    }
}

fn dims(d: Dimensions) -> (usize, usize) {
    // (rows, columns)
    match d {
        Dimensions::Scalar => (1, 1),
        Dimensions::Vec2 => (2, 1),
        Dimensions::Vec3 => (3, 1),
        Dimensions::Vec4 => (4, 1),
        Dimensions::Mat2 => (2, 2),
        Dimensions::Mat3 => (3, 3),
        Dimensions::Mat4 => (4, 4),
    }
}

/// Byte layout of one element: matrix columns start on 4-byte boundaries (§3.6.2.4).
struct Layout {
    comp: usize,
    rows: usize,
    cols: usize,
    col_stride: usize,
    element: usize,
}

fn layout(t: DataType, d: Dimensions) -> Layout {
    let comp = component_size(t);
    let (rows, cols) = dims(d);
    let col_stride = if cols > 1 {
        (comp * rows).div_ceil(4) * 4
    } else {
        comp * rows
    };
    Layout {
        comp,
        rows,
        cols,
        col_stride,
        element: col_stride * cols,
    }
}

/// One component as float: §3.11's formulas for normalized integers (KHR_mesh_quantization
/// uses the same), the plain value otherwise.
fn read_component(bytes: &[u8], t: DataType, normalized: bool) -> f32 {
    let b = |n: usize| -> [u8; 4] {
        let mut a = [0u8; 4];
        for (d, s) in a.iter_mut().zip(bytes.iter().take(n)) {
            *d = *s;
        }
        a
    };
    let [b0, b1, _, _] = b(2);
    match t {
        DataType::F32 => f32::from_le_bytes(b(4)),
        DataType::U32 => u32::from_le_bytes(b(4)) as f32,
        DataType::U8 => {
            let v = b0 as f32;
            if normalized { v / 255.0 } else { v }
        }
        DataType::I8 => {
            let v = b0 as i8 as f32;
            if normalized { (v / 127.0).max(-1.0) } else { v }
        }
        DataType::U16 => {
            let v = u16::from_le_bytes([b0, b1]) as f32;
            if normalized { v / 65535.0 } else { v }
        }
        DataType::I16 => {
            let v = i16::from_le_bytes([b0, b1]) as f32;
            if normalized {
                (v / 32767.0).max(-1.0)
            } else {
                v
            }
        }
    }
}

fn read_uint(bytes: &[u8], t: DataType) -> Option<u32> {
    let mut a = [0u8; 4];
    for (d, s) in a.iter_mut().zip(bytes) {
        *d = *s;
    }
    match t {
        DataType::U8 => Some(a[0] as u32),
        DataType::U16 => Some(u16::from_le_bytes([a[0], a[1]]) as u32),
        DataType::U32 => Some(u32::from_le_bytes(a)),
        _ => None,
    }
}

/// An accessor's checked description.
struct Desc<'r> {
    index: usize,
    json: &'r gltf::json::Accessor,
    t: DataType,
    d: Dimensions,
    count: usize,
    offset: usize,
}

fn describe<'r>(cx: &Context<'r>, index: usize) -> Result<Desc<'r>, AccessorError> {
    let json = cx.root.accessors.get(index).ok_or(AccessorError::Type {
        accessor: index,
        expected: "an accessor".into(),
        actual: format!("index past the {} accessors", cx.root.accessors.len()),
    })?;
    let Checked::Valid(t) = json.component_type else {
        return Err(AccessorError::Enum {
            accessor: index,
            what: "componentType",
        });
    };
    let Checked::Valid(d) = json.type_ else {
        return Err(AccessorError::Enum {
            accessor: index,
            what: "type",
        });
    };
    let size = |what, value: u64| {
        usize::try_from(value).map_err(|_| AccessorError::Size {
            accessor: index,
            what,
            value,
        })
    };
    Ok(Desc {
        index,
        json,
        t: t.0,
        d,
        count: size("count", json.count.0)?,
        offset: size("byteOffset", json.byte_offset.map_or(0, |o| o.0))?,
    })
}

/// The checked bytes of buffer view `view` inside its buffer.
fn view_bytes<'b>(
    cx: &Context<'b>,
    accessor: usize,
    view: usize,
) -> Result<(&'b [u8], Option<usize>), AccessorError> {
    let v = cx
        .root
        .buffer_views
        .get(view)
        .ok_or(AccessorError::Buffer {
            accessor,
            view,
            buffer: usize::MAX,
        })?;
    let buffer = v.buffer.value();
    let data = cx.buffers.get(buffer).ok_or(AccessorError::Buffer {
        accessor,
        view,
        buffer,
    })?;
    let start = v.byte_offset.map_or(0, |o| o.0);
    let end = start.saturating_add(v.byte_length.0);
    if end > data.len() as u64 {
        return Err(AccessorError::OutOfBounds {
            accessor,
            count: 0,
            element: 0,
            stride: 0,
            offset: start as usize,
            needed: end,
            available: data.len() as u64,
        });
    }
    Ok((
        &data[start as usize..end as usize],
        v.byte_stride.map(|s| s.0),
    ))
}

/// The checked byte range of the accessor's elements inside its view: (bytes, stride).
fn elements<'b>(
    cx: &Context<'b>,
    a: &Desc,
    lay: &Layout,
    view: usize,
) -> Result<(&'b [u8], usize), AccessorError> {
    let (bytes, stride) = view_bytes(cx, a.index, view)?;
    let stride = stride.unwrap_or(lay.element);
    if stride < lay.element {
        return Err(AccessorError::Stride {
            accessor: a.index,
            stride,
            element: lay.element,
        });
    }
    if a.count == 0 {
        return Ok((&bytes[0..0], stride));
    }
    // §3.6.2.4: offset + stride * (count - 1) + element size <= view length.
    let needed = (stride as u64)
        .checked_mul(a.count as u64 - 1)
        .and_then(|x| x.checked_add(lay.element as u64))
        .and_then(|x| x.checked_add(a.offset as u64))
        .unwrap_or(u64::MAX);
    if needed > bytes.len() as u64 {
        return Err(AccessorError::OutOfBounds {
            accessor: a.index,
            count: a.count,
            element: lay.element,
            stride,
            offset: a.offset,
            needed,
            available: bytes.len() as u64,
        });
    }
    Ok((&bytes[a.offset..needed as usize], stride))
}

fn check_shape(a: &Desc, expected: &[Dimensions]) -> Result<(), AccessorError> {
    if expected.contains(&a.d) {
        Ok(())
    } else {
        Err(AccessorError::Type {
            accessor: a.index,
            expected: expected
                .iter()
                .map(|d| format!("{d:?}"))
                .collect::<Vec<_>>()
                .join(" or "),
            actual: format!("{:?}", a.d),
        })
    }
}

/// Error for a read: the accessor problem placed, or the budget exceeded.
pub(super) type ReadResult<T> = Result<T, Problem>;

/// Reads accessor `index` element by element with `decode`, applying sparse values, after
/// taking `count * out_size` bytes from the budget.
fn read<T: Copy>(
    cx: &Context,
    index: usize,
    place: &str,
    shapes: &[Dimensions],
    out_size: usize,
    check_type: impl Fn(&Desc) -> Result<(), AccessorError>,
    decode: impl Fn(&[u8], &Desc, &Layout) -> T,
) -> ReadResult<Vec<T>> {
    let err = |e| Problem::Accessor {
        place: place.to_owned(),
        source: e,
    };
    let a = describe(cx, index).map_err(err)?;
    check_shape(&a, shapes).map_err(err)?;
    check_type(&a).map_err(err)?;
    let lay = layout(a.t, a.d);
    // Stored elements are bounded by the data; zero-filled ones only by the budget.
    let base = match a.json.buffer_view {
        Some(v) => Some(elements(cx, &a, &lay, v.value()).map_err(err)?),
        None => None,
    };
    cx.spend(place, (a.count as u64).saturating_mul(out_size as u64))?;
    let mut out: Vec<T> = match base {
        Some((bytes, stride)) => (0..a.count)
            .map(|i| decode(bytes.get(i * stride..).unwrap_or(&[]), &a, &lay))
            .collect(),
        // Zeros, as decoded: a VEC3 read as four floats gets its padding.
        None => vec![decode(&[0; 64], &a, &lay); a.count],
    };
    if let Some(sparse) = &a.json.sparse {
        let (indices, values) = sparse_parts(cx, &a, sparse, &lay).map_err(err)?;
        for (i, index) in indices.into_iter().enumerate() {
            let value = decode(values.get(i * lay.element..).unwrap_or(&[]), &a, &lay);
            if let Some(slot) = out.get_mut(index as usize) {
                *slot = value;
            }
        }
    }
    Ok(out)
}

/// Reads accessor `index` as floats, `N` per element (N = rows * columns, matrices
/// column-major), padding to N with `pad` (VEC3 colours read as VEC4). Non-finite values are an
/// error. `place` names the use ("mesh 0 primitive 1 POSITION") in errors.
pub(super) fn read_f32<const N: usize>(
    cx: &Context,
    index: usize,
    place: &str,
    shapes: &[Dimensions],
    pad: f32,
) -> ReadResult<Vec<[f32; N]>> {
    let out = read(
        cx,
        index,
        place,
        shapes,
        4 * N,
        |_| Ok(()),
        |e, a, lay| {
            let mut out = [pad; N];
            let mut k = 0;
            for c in 0..lay.cols {
                for r in 0..lay.rows {
                    if k < N {
                        let at = c * lay.col_stride + r * lay.comp;
                        out[k] = read_component(e.get(at..).unwrap_or(&[]), a.t, a.json.normalized);
                    }
                    k += 1;
                }
            }
            out
        },
    )?;
    if let Some(element) = out.iter().position(|v| v.iter().any(|x| !x.is_finite())) {
        return Err(Problem::Accessor {
            place: place.to_owned(),
            source: AccessorError::NonFinite {
                accessor: index,
                element,
            },
        });
    }
    Ok(out)
}

/// Reads an integer accessor (unsigned components only), `N` per element.
pub(super) fn read_u32<const N: usize>(
    cx: &Context,
    index: usize,
    place: &str,
    shapes: &[Dimensions],
) -> ReadResult<Vec<[u32; N]>> {
    read(
        cx,
        index,
        place,
        shapes,
        4 * N,
        |a| {
            if matches!(a.t, DataType::U8 | DataType::U16 | DataType::U32) {
                Ok(())
            } else {
                Err(AccessorError::Type {
                    accessor: a.index,
                    expected: "unsigned byte, short or int components".into(),
                    actual: format!("{:?}", a.t),
                })
            }
        },
        |e, a, lay| {
            let mut out = [0u32; N];
            for (r, o) in out.iter_mut().enumerate().take(lay.rows) {
                *o = read_uint(e.get(r * lay.comp..).unwrap_or(&[]), a.t).unwrap_or(0);
            }
            out
        },
    )
}

/// Checked sparse indices (all below the accessor's count) and the packed value bytes.
fn sparse_parts<'b>(
    cx: &Context<'b>,
    a: &Desc,
    sparse: &gltf::json::accessor::sparse::Sparse,
    lay: &Layout,
) -> Result<(Vec<u32>, &'b [u8]), AccessorError> {
    let accessor = a.index;
    let n = usize::try_from(sparse.count.0).map_err(|_| AccessorError::Size {
        accessor,
        what: "sparse.count",
        value: sparse.count.0,
    })?;
    let Checked::Valid(itype) = sparse.indices.component_type else {
        return Err(AccessorError::Enum {
            accessor,
            what: "sparse.indices.componentType",
        });
    };
    let itype = itype.0;
    let isize = component_size(itype);
    let take = |what: &'static str, view: usize, offset: u64, size: usize| {
        let (bytes, _) = view_bytes(cx, accessor, view)?;
        let needed = (n as u64).saturating_mul(size as u64);
        let end = offset.saturating_add(needed);
        if end > bytes.len() as u64 {
            return Err(AccessorError::SparseBounds {
                accessor,
                what,
                offset: offset as usize,
                needed,
                available: bytes.len() as u64,
            });
        }
        Ok(&bytes[offset as usize..end as usize])
    };
    let ibytes = take(
        "sparse indices",
        sparse.indices.buffer_view.value(),
        sparse.indices.byte_offset.0,
        isize,
    )?;
    let vbytes = take(
        "sparse values",
        sparse.values.buffer_view.value(),
        sparse.values.byte_offset.0,
        lay.element,
    )?;
    let mut indices = Vec::with_capacity(n);
    for at in 0..n {
        let index = read_uint(&ibytes[at * isize..], itype).unwrap_or(0);
        if index as usize >= a.count {
            return Err(AccessorError::SparseIndex {
                accessor,
                at,
                index,
                count: a.count,
            });
        }
        indices.push(index);
    }
    Ok((indices, vbytes))
}
