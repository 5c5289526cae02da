//! Binary encoding of a run's time histories: named series of equal length stored as
//! little-endian `f64`, the values the peaks of the run's JSON result were taken from, so a
//! history's extreme is the stored peak to the last bit. Blobs of the earlier `f32` layout
//! (`FLH1`, 6·10⁻⁸ relative, which disagreed with the peaks in the 7th digit) still decode.
//!
//! Layout: `b"FLH2"` (`b"FLH1"`: f32 samples), u32 series count, u32 samples per series, then
//! per series a u16 name length and the UTF-8 name, then the samples of every series in order.

const MAGIC: &[u8; 4] = b"FLH2";
const MAGIC_F32: &[u8; 4] = b"FLH1";

/// Named series of equal length (the first is usually time).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SeriesSet {
    pub names: Vec<String>,
    pub series: Vec<Vec<f64>>,
}

impl SeriesSet {
    /// The series called `name`.
    pub fn get(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.series[i].as_slice())
    }
}

/// Why a blob could not be decoded or a set encoded.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HistoryCodecError {
    #[error("not a flexloads history blob")]
    Magic,
    #[error("history blob truncated")]
    Truncated,
    #[error("series {0:?} has a different length")]
    Ragged(String),
    #[error("series name {0:?} too long or not UTF-8")]
    Name(String),
}

/// Encodes `set` (all series must have the same length).
pub fn encode_series(set: &SeriesSet) -> Result<Vec<u8>, HistoryCodecError> {
    let n = set.series.first().map_or(0, Vec::len);
    let mut out = Vec::with_capacity(12 + set.series.len() * (n * 8 + 24));
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&(set.series.len() as u32).to_le_bytes());
    out.extend_from_slice(&(n as u32).to_le_bytes());
    for (name, s) in set.names.iter().zip(&set.series) {
        if s.len() != n {
            return Err(HistoryCodecError::Ragged(name.clone()));
        }
        let len = u16::try_from(name.len()).map_err(|_| HistoryCodecError::Name(name.clone()))?;
        out.extend_from_slice(&len.to_le_bytes());
        out.extend_from_slice(name.as_bytes());
    }
    for s in &set.series {
        for &v in s {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }
    Ok(out)
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], HistoryCodecError> {
        let end = self.at.checked_add(n).ok_or(HistoryCodecError::Truncated)?;
        let s = self
            .bytes
            .get(self.at..end)
            .ok_or(HistoryCodecError::Truncated)?;
        self.at = end;
        Ok(s)
    }
    fn u32(&mut self) -> Result<usize, HistoryCodecError> {
        let b = self.take(4)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize)
    }
}

/// Decodes a blob written by [`encode_series`].
pub fn decode_series(bytes: &[u8]) -> Result<SeriesSet, HistoryCodecError> {
    let mut r = Reader { bytes, at: 0 };
    let width = match r.take(4)? {
        m if m == MAGIC => 8,
        m if m == MAGIC_F32 => 4,
        _ => return Err(HistoryCodecError::Magic),
    };
    let count = r.u32()?;
    let n = r.u32()?;
    // Every series needs at least its name length and samples: reject absurd headers early.
    if count.saturating_mul(n.saturating_mul(width).saturating_add(2)) > bytes.len() {
        return Err(HistoryCodecError::Truncated);
    }
    let mut names = Vec::with_capacity(count);
    for _ in 0..count {
        let b = r.take(2)?;
        let len = usize::from(u16::from_le_bytes([b[0], b[1]]));
        let name = std::str::from_utf8(r.take(len)?)
            .map_err(|_| HistoryCodecError::Name(String::new()))?;
        names.push(name.to_string());
    }
    let mut series = Vec::with_capacity(count);
    for _ in 0..count {
        let raw = r.take(n * width)?;
        series.push(if width == 8 {
            raw.chunks_exact(8)
                .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
                .collect()
        } else {
            raw.chunks_exact(4)
                .map(|c| f64::from(f32::from_le_bytes([c[0], c[1], c[2], c[3]])))
                .collect()
        });
    }
    Ok(SeriesSet { names, series })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_is_exact_so_the_peak_of_a_history_is_the_stored_peak() {
        let moment = vec![5.1229e5, 1_593_541.234_567_89, -5.6e5, 0.0, 1.0 / 3.0];
        let set = SeriesSet {
            names: vec!["time".into(), "wing_root_right/bending_moment".into()],
            series: vec![
                (0..5).map(|i| f64::from(i) * 0.0025).collect(),
                moment.clone(),
            ],
        };
        let blob = encode_series(&set).unwrap();
        assert_eq!(blob.len(), 12 + 2 + 4 + 2 + 30 + 2 * 5 * 8);
        let back = decode_series(&blob).unwrap();
        assert_eq!(back, set);
        let peak = moment.iter().copied().fold(f64::MIN, f64::max);
        let stored = back.series[1].iter().copied().fold(f64::MIN, f64::max);
        assert_eq!(stored.to_bits(), peak.to_bits());
    }

    #[test]
    fn blobs_of_the_f32_layout_still_decode() {
        let mut blob = b"FLH1".to_vec();
        blob.extend_from_slice(&1u32.to_le_bytes());
        blob.extend_from_slice(&2u32.to_le_bytes());
        blob.extend_from_slice(&1u16.to_le_bytes());
        blob.extend_from_slice(b"m");
        for v in [1.5f32, -2.25] {
            blob.extend_from_slice(&v.to_le_bytes());
        }
        let back = decode_series(&blob).unwrap();
        assert_eq!(back.names, vec!["m".to_string()]);
        assert_eq!(back.series, vec![vec![1.5, -2.25]]);
    }

    #[test]
    fn corrupt_blobs_are_errors() {
        assert_eq!(decode_series(b"XXXX"), Err(HistoryCodecError::Magic));
        assert_eq!(
            decode_series(b"FLH1\x01"),
            Err(HistoryCodecError::Truncated)
        );
        let mut huge = b"FLH1".to_vec();
        huge.extend_from_slice(&u32::MAX.to_le_bytes());
        huge.extend_from_slice(&u32::MAX.to_le_bytes());
        assert_eq!(decode_series(&huge), Err(HistoryCodecError::Truncated));
        let ragged = SeriesSet {
            names: vec!["a".into(), "b".into()],
            series: vec![vec![1.0], vec![]],
        };
        assert!(matches!(
            encode_series(&ragged),
            Err(HistoryCodecError::Ragged(_))
        ));
    }
}
