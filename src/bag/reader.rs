//! Reading an MCAP file message by message, chunk by chunk (docs/deployment.md §1).
//!
//! An indexed file (one with a summary section, as `ros2 bag record`, Foxglove and the Python
//! `mcap` writer leave it) is read one chunk at a time through the summary's chunk indexes, in
//! file order: memory holds one chunk, not the file. A chunk that cannot be read (bad offset,
//! unknown compression, corrupt compressed data, CRC mismatch, a record cut short) is reported
//! as an [`Unreadable`] part naming its log-time range and topics, and none of its messages is
//! used (they are handed on only once the whole chunk has been read and checked). A file
//! without a summary (a recording that was cut off) or without chunk indexes is read linearly
//! from the start; there, the first unreadable record ends the reading and is reported the same
//! way, with the rest of the file as its range.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufReader, Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use mcap::read::{ChannelAccumulator, ChunkReader};
use mcap::records::{op, Record};
use mcap::sans_io::{SummaryReadEvent, SummaryReader, SummaryReaderOptions};
use mcap::{Channel, Summary};

use crate::error::{Error, Result};

/// One message as the import sees it.
pub struct Msg<'a> {
    pub channel: &'a Channel<'static>,
    /// Nanoseconds since the epoch, as recorded.
    pub log_time: u64,
    pub data: &'a [u8],
}

/// A part of the file that could not be read.
#[derive(Debug, Clone, PartialEq)]
pub struct Unreadable {
    /// Byte offset of the chunk (`None`: reading linearly, the rest of the file).
    pub offset: Option<u64>,
    /// Log-time range of the messages it held, ns (linear reading: from the last message read).
    pub start_ns: u64,
    /// `None`: to the end of the file.
    pub end_ns: Option<u64>,
    /// Topics it held, where the index says.
    pub topics: Vec<String>,
    pub error: String,
}

impl Unreadable {
    /// A sentence naming the part, its times and topics.
    pub fn describe(&self) -> String {
        let topics = if self.topics.is_empty() { String::new() } else { format!(" (topics {})", self.topics.join(", ")) };
        match (self.offset, self.end_ns) {
            (Some(at), Some(end)) => format!(
                "unreadable chunk at byte {at}: the messages logged from {} to {}{topics} are left out: {}",
                ns_text(self.start_ns),
                ns_text(end),
                self.error
            ),
            _ => format!(
                "unreadable data after the message logged at {}: the rest of the file is left out: {}",
                ns_text(self.start_ns),
                self.error
            ),
        }
    }
}

/// `1700000000.050000000 s`.
pub fn ns_text(ns: u64) -> String {
    format!("{}.{:09} s", ns / 1_000_000_000, ns % 1_000_000_000)
}

/// What the reading found.
#[derive(Debug, Clone, Default)]
pub struct ReadStats {
    pub bytes: u64,
    pub messages: u64,
    pub chunks: u64,
    /// Read through the summary's chunk indexes (else linearly).
    pub indexed: bool,
    /// Why the summary was not used, if it was not.
    pub linear_reason: Option<String>,
}

/// An opened bag.
pub struct Bag {
    path: PathBuf,
    file: File,
    size: u64,
    summary: Option<Summary>,
    summary_error: Option<String>,
}

impl Bag {
    /// Open a bag and read its summary, if it has one.
    pub fn open(path: &Path) -> Result<Bag> {
        let mut file = File::open(path).map_err(|e| Error::io(path, e))?;
        let size = file.metadata().map_err(|e| Error::io(path, e))?.len();
        let mut magic = [0u8; 8];
        let n = file.read(&mut magic).map_err(|e| Error::io(path, e))?;
        if n < 8 || magic != *mcap::MAGIC {
            let hint = if magic.starts_with(b"SQLite format") {
                " (this is rosbag2's sqlite3 storage: convert it with `ros2 bag convert` to MCAP storage)"
            } else {
                ""
            };
            return Err(Error::data(path, format!("not an MCAP file: it does not start with the MCAP magic bytes{hint}")));
        }
        let (summary, summary_error) = match read_summary(&mut file, size) {
            Ok(s) => (s, None),
            Err(e) => (None, Some(e)),
        };
        Ok(Bag { path: path.to_path_buf(), file, size, summary, summary_error })
    }

    /// Channels by topic as the summary lists them (empty without a summary).
    pub fn summary_channels(&self) -> BTreeMap<String, Arc<Channel<'static>>> {
        self.summary.as_ref().map(|s| s.channels.values().map(|c| (c.topic.clone(), c.clone())).collect()).unwrap_or_default()
    }

    /// Messages per channel id, from the summary's statistics, if any.
    pub fn summary_counts(&self) -> Option<BTreeMap<u16, u64>> {
        self.summary.as_ref().and_then(|s| s.stats.as_ref()).map(|st| st.channel_message_counts.clone())
    }

    /// Hand every readable message to `each` in file order; report unreadable parts to `bad`.
    pub fn for_each(
        &mut self,
        mut each: impl FnMut(Msg) -> Result<()>,
        mut bad: impl FnMut(Unreadable) -> Result<()>,
    ) -> Result<ReadStats> {
        let mut stats = ReadStats { bytes: self.size, ..Default::default() };
        let chunked = self.summary.as_ref().filter(|s| !s.chunk_indexes.is_empty());
        let Some(summary) = chunked else {
            stats.linear_reason = Some(match (&self.summary_error, &self.summary) {
                (Some(e), _) if e.contains("magic") => "it does not end with the MCAP magic bytes, so it has no summary (was the recording cut off?)".into(),
                (Some(e), _) => format!("its summary section is unreadable ({e})"),
                (None, None) => "it has no summary section (was the recording cut off?)".into(),
                (None, Some(_)) => "its summary lists no chunks".into(),
            });
            self.linear(&mut stats, &mut each, &mut bad)?;
            return Ok(stats);
        };
        stats.indexed = true;
        let mut indexes = summary.chunk_indexes.clone();
        indexes.sort_by_key(|c| c.chunk_start_offset);
        let mut channels = ChannelAccumulator::from_summary(summary);
        let mut buf = Vec::new();
        let mut pending: Vec<(u16, u64, Vec<u8>)> = Vec::new();
        for index in &indexes {
            stats.chunks += 1;
            pending.clear();
            let res = read_chunk(&mut self.file, self.size, index, &mut buf, &mut channels, &mut pending);
            match res {
                Ok(()) => {
                    for (id, log_time, data) in &pending {
                        let channel = channels.get(*id).ok_or_else(|| {
                            Error::data(&self.path, format!("a message logged at {} names channel {id}, which no channel record defines", ns_text(*log_time)))
                        })?;
                        stats.messages += 1;
                        each(Msg { channel: &channel, log_time: *log_time, data })?;
                    }
                }
                Err(e) => {
                    let topics = index
                        .message_index_offsets
                        .keys()
                        .filter_map(|id| summary.channels.get(id).map(|c| c.topic.clone()))
                        .collect();
                    bad(Unreadable {
                        offset: Some(index.chunk_start_offset),
                        start_ns: index.message_start_time,
                        end_ns: Some(index.message_end_time),
                        topics,
                        error: e,
                    })?;
                }
            }
        }
        Ok(stats)
    }

    fn linear(
        &mut self,
        stats: &mut ReadStats,
        each: &mut impl FnMut(Msg) -> Result<()>,
        bad: &mut impl FnMut(Unreadable) -> Result<()>,
    ) -> Result<()> {
        self.file.seek(SeekFrom::Start(0)).map_err(|e| Error::io(&self.path, e))?;
        let opts = mcap::sans_io::LinearReaderOptions::default().with_validate_chunk_crcs(true);
        let reader = mcap::io::MessageReader::new_with_options(BufReader::new(&mut self.file), opts);
        let mut last = 0u64;
        for m in reader {
            match m {
                Ok(m) => {
                    stats.messages += 1;
                    last = last.max(m.log_time);
                    each(Msg { channel: &m.channel, log_time: m.log_time, data: &m.data })?;
                }
                Err(e) => {
                    return bad(Unreadable { offset: None, start_ns: last, end_ns: None, topics: vec![], error: e.to_string() });
                }
            }
        }
        Ok(())
    }
}

fn read_summary(file: &mut File, size: u64) -> std::result::Result<Option<Summary>, String> {
    let mut reader = SummaryReader::new_with_options(SummaryReaderOptions::default().with_file_size(size));
    while let Some(event) = reader.next_event() {
        match event.map_err(|e| e.to_string())? {
            SummaryReadEvent::ReadRequest(n) => {
                let got = file.read(reader.insert(n)).map_err(|e| e.to_string())?;
                reader.notify_read(got);
            }
            SummaryReadEvent::SeekRequest(to) => {
                let pos = file.seek(to).map_err(|e| e.to_string())?;
                reader.notify_seeked(pos);
            }
        }
    }
    Ok(reader.finish())
}

/// Read one chunk whole and check it; its messages go to `out` only if all of it is readable.
fn read_chunk(
    file: &mut File,
    size: u64,
    index: &mcap::records::ChunkIndex,
    buf: &mut Vec<u8>,
    channels: &mut ChannelAccumulator<'static>,
    out: &mut Vec<(u16, u64, Vec<u8>)>,
) -> std::result::Result<(), String> {
    let end = index.chunk_start_offset.checked_add(index.chunk_length).filter(|e| *e <= size);
    if end.is_none() || index.chunk_length < 9 {
        return Err(format!("its index points past the end of the file ({} bytes at offset {})", index.chunk_length, index.chunk_start_offset));
    }
    let len = usize::try_from(index.chunk_length).map_err(|_| "the chunk is too large for this machine".to_string())?;
    buf.resize(len, 0);
    file.seek(SeekFrom::Start(index.chunk_start_offset)).map_err(|e| e.to_string())?;
    file.read_exact(buf).map_err(|e| e.to_string())?;
    if buf[0] != op::CHUNK {
        return Err(format!("its index points at a record of opcode {:#04x}, not a chunk", buf[0]));
    }
    let (header, data) = match mcap::parse_record(op::CHUNK, &buf[9..]).map_err(|e| e.to_string())? {
        Record::Chunk { header, data } => (header, data),
        _ => return Err("its index does not point at a chunk".into()),
    };
    for rec in ChunkReader::new(header, &data).map_err(|e| e.to_string())? {
        match rec.map_err(|e| e.to_string())? {
            Record::Message { header, data } => out.push((header.channel_id, header.log_time, data.into_owned())),
            Record::Schema { header, data } => channels.add_schema(header, data.into_owned().into()).map_err(|e| e.to_string())?,
            Record::Channel(c) => channels.add_channel(c).map_err(|e| e.to_string())?,
            _ => {}
        }
    }
    Ok(())
}
