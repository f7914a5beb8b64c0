//! A minimal reader of a C3D parameter section, for the few parameters that `c3dio` 0.8 consumes
//! while parsing and does not hand on intact (`FORCE_PLATFORM:CAL_MATRIX`, `EVENT:TIMES`) and for
//! optional groups (`PROCESSING`, `TRIAL`). Values are stored in the file's own order (the first
//! dimension varies fastest).

use std::collections::HashMap;

/// One parameter's values, widened to `f64` (characters are kept as a string).
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// Numbers (byte, integer or float parameters), first dimension fastest.
    Numbers(Vec<f64>),
    /// A character parameter, all of it.
    Text(String),
}

/// The parameters of a file by `GROUP:NAME` (upper case), with their dimensions.
pub type Parameters = HashMap<String, (Vec<usize>, Value)>;

#[derive(Clone, Copy)]
enum Processor {
    Intel,
    Dec,
    Mips,
}

impl Processor {
    fn i16(self, b: [u8; 2]) -> i16 {
        match self {
            Processor::Mips => i16::from_be_bytes(b),
            _ => i16::from_le_bytes(b),
        }
    }
    fn f32(self, b: [u8; 4]) -> f32 {
        match self {
            Processor::Intel => f32::from_le_bytes(b),
            Processor::Mips => f32::from_be_bytes(b),
            // A VAX F-float: swap the 16-bit words; the exponent bias differs by 2 (÷ 4).
            Processor::Dec => f32::from_le_bytes([b[2], b[3], b[0], b[1]]) / 4.0,
        }
    }
}

/// Reads the parameter section of the C3D bytes; `None` if it is not where the header says or is
/// cut short (the caller names the file).
pub fn read(bytes: &[u8]) -> Option<Parameters> {
    let block = *bytes.first()? as usize;
    if block == 0 || bytes.get(1) != Some(&0x50) {
        return None;
    }
    let start = (block - 1) * 512;
    let processor = match *bytes.get(start + 3)? {
        84 => Processor::Intel,
        85 => Processor::Dec,
        86 => Processor::Mips,
        _ => return None,
    };
    let blocks = *bytes.get(start + 2)? as usize;
    let end = (start + blocks.max(1) * 512).min(bytes.len());
    let mut groups: HashMap<i8, String> = HashMap::new();
    let mut raw: Vec<(i8, String, Vec<usize>, Value)> = Vec::new();
    let mut at = start + 4;
    while at + 2 <= end {
        let name_len = (bytes[at] as i8).unsigned_abs() as usize;
        let id = bytes[at + 1] as i8;
        if name_len == 0 {
            break;
        }
        let name = String::from_utf8_lossy(bytes.get(at + 2..at + 2 + name_len)?)
            .trim()
            .to_uppercase();
        let next_at = at + 2 + name_len;
        let next = processor.i16([*bytes.get(next_at)?, *bytes.get(next_at + 1)?]);
        let body = next_at + 2;
        if id < 0 {
            groups.insert(-id, name);
        } else {
            let kind = *bytes.get(body)? as i8;
            let ndims = *bytes.get(body + 1)? as usize;
            let dims: Vec<usize> = bytes
                .get(body + 2..body + 2 + ndims)?
                .iter()
                .map(|&d| d as usize)
                .collect();
            let count: usize = dims.iter().product();
            let data = body + 2 + ndims;
            let size = kind.unsigned_abs() as usize;
            let chunk = bytes.get(data..data + count * size)?;
            let value = match kind {
                -1 => Value::Text(String::from_utf8_lossy(chunk).into_owned()),
                1 => Value::Numbers(chunk.iter().map(|&b| b as f64).collect()),
                2 => Value::Numbers(
                    chunk
                        .chunks_exact(2)
                        .map(|c| processor.i16([c[0], c[1]]) as f64)
                        .collect(),
                ),
                4 => Value::Numbers(
                    chunk
                        .chunks_exact(4)
                        .map(|c| processor.f32([c[0], c[1], c[2], c[3]]) as f64)
                        .collect(),
                ),
                _ => return None,
            };
            raw.push((id, name, dims, value));
        }
        if next <= 0 {
            break;
        }
        at = next_at + next as usize;
    }
    Some(
        raw.into_iter()
            .filter_map(|(id, name, dims, value)| {
                let group = groups.get(&id)?;
                Some((format!("{group}:{name}"), (dims, value)))
            })
            .collect(),
    )
}

/// The numbers of `GROUP:NAME`, if it is a numeric parameter.
pub fn numbers<'a>(parameters: &'a Parameters, key: &str) -> Option<&'a [f64]> {
    match parameters.get(key) {
        Some((_, Value::Numbers(v))) => Some(v),
        _ => None,
    }
}

/// The strings of a character parameter of dimensions `[width, count]` (or one string).
pub fn strings(parameters: &Parameters, key: &str) -> Vec<String> {
    match parameters.get(key) {
        Some((dims, Value::Text(t))) => {
            let width = dims.first().copied().unwrap_or(t.len()).max(1);
            let chars: Vec<char> = t.chars().collect();
            chars
                .chunks(width)
                .map(|c| c.iter().collect::<String>().trim().to_string())
                .collect()
        }
        _ => Vec::new(),
    }
}
