//! [`McapLog`]: a run's MCAP file. Messages go to `NAME.mcap.tmp`; [`McapLog::finish`] writes the
//! summary and indexes and only then renames the file to `NAME.mcap`. A run that is killed, or
//! whose log is dropped unfinished, leaves only a `.tmp` file: nothing that looks complete.

use super::time::log_time_ns;
use super::topic::{LogMessage, Topic};
use crate::error::{Error, Result};
use mcap::records::MessageHeader;
use mcap::{Compression, WriteOptions, Writer};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::JoinHandle;

/// Schema encoding of every channel.
pub const SCHEMA_ENCODING: &str = "jsonschema";
/// Message encoding of every channel.
pub const MESSAGE_ENCODING: &str = "json";
/// zstd level of the chunks: 1, zstd's fastest positive level. On a walk's log it compresses
/// better than the default 3 (0.6 of level −3's file) at about level −3's cost
/// (docs/benchmarks.md, "Disk").
pub const ZSTD_LEVEL: i32 = 1;

/// An MCAP log being written. The calling thread serialises the messages; a writer thread owns
/// the file and does the chunking, zstd compression and writing, so a walk does not wait for them.
pub struct McapLog {
    /// Batches of messages to the writer thread; `None` once finished.
    sender: Option<SyncSender<Batch>>,
    writer: Option<JoinHandle<Result<()>>>,
    /// The file written to until [`McapLog::finish`].
    temporary: PathBuf,
    /// The file's name once finished.
    path: PathBuf,
    /// Channel id of each topic, [`Topic::ALL`] order.
    channels: [u16; 6],
    /// Next sequence number of each topic.
    sequence: [u32; 6],
    /// Messages serialised since the last batch was sent.
    batch: Batch,
    messages: u64,
}

/// Serialised messages on their way to the writer thread: headers and the end of each message's
/// bytes in `data`.
#[derive(Default)]
struct Batch {
    headers: Vec<(MessageHeader, usize)>,
    data: Vec<u8>,
}

/// A batch is sent once its data reaches this many bytes.
const BATCH_BYTES: usize = 256 * 1024;
/// Batches in flight before the calling thread waits for the writer.
const BATCHES_IN_FLIGHT: usize = 8;

fn failed(file: &Path, e: impl std::fmt::Display) -> Error {
    Error::Log {
        file: file.to_path_buf(),
        reason: e.to_string(),
    }
}

/// The temporary name of a log that will be `path` when finished: `path` + `.tmp`.
pub fn temporary_path(path: &Path) -> PathBuf {
    let mut name = path.as_os_str().to_os_string();
    name.push(".tmp");
    PathBuf::from(name)
}

impl McapLog {
    /// Starts the log that will be `path` (e.g. `run/run.mcap`; its folder must exist): creates
    /// `path.tmp`, registers every channel of [`Topic::ALL`] with its schema and starts the
    /// writer thread.
    pub fn create(path: impl AsRef<Path>) -> Result<McapLog> {
        let path = path.as_ref().to_path_buf();
        let temporary = temporary_path(&path);
        let file = File::create(&temporary).map_err(|source| Error::Write {
            file: temporary.clone(),
            source,
        })?;
        let mut writer = WriteOptions::new()
            .compression(Some(Compression::Zstd))
            // The mcap crate takes the level as u32 and hands it to zstd as i32.
            .compression_level(ZSTD_LEVEL as u32)
            .compression_threads(0)
            .profile("")
            .library(concat!("heelstrike ", env!("CARGO_PKG_VERSION")))
            .create(BufWriter::new(file))
            .map_err(|e| failed(&temporary, e))?;
        let mut channels = [0u16; 6];
        for topic in Topic::ALL {
            let schema = writer
                .add_schema(topic.schema_name(), SCHEMA_ENCODING, topic.schema())
                .map_err(|e| failed(&temporary, e))?;
            channels[topic.index()] = writer
                .add_channel(schema, topic.name(), MESSAGE_ENCODING, &BTreeMap::new())
                .map_err(|e| failed(&temporary, e))?;
        }
        let (sender, receiver) = sync_channel(BATCHES_IN_FLIGHT);
        let file_name = temporary.clone();
        let handle = std::thread::Builder::new()
            .name("mcap writer".into())
            .spawn(move || write_batches(writer, receiver, &file_name))
            .map_err(|source| Error::Write {
                file: temporary.clone(),
                source,
            })?;
        Ok(McapLog {
            sender: Some(sender),
            writer: Some(handle),
            temporary,
            path,
            channels,
            sequence: [0; 6],
            batch: Batch::default(),
            messages: 0,
        })
    }

    /// Sends the pending batch to the writer thread.
    fn send(&mut self) -> Result<()> {
        let batch = std::mem::take(&mut self.batch);
        let sender = self.sender.as_ref().expect("a log being written");
        if sender.send(batch).is_err() {
            // The writer stopped on an error: report it.
            return Err(self
                .join()
                .err()
                .unwrap_or_else(|| failed(&self.temporary, "the writer thread stopped")));
        }
        Ok(())
    }

    /// Waits for the writer thread and returns its result.
    fn join(&mut self) -> Result<()> {
        self.sender = None;
        match self.writer.take().map(JoinHandle::join) {
            Some(Ok(result)) => result,
            Some(Err(_)) => Err(failed(&self.temporary, "the writer thread panicked")),
            None => Ok(()),
        }
    }

    /// Logs `message` on its channel at simulated time `t_s` (s, ≥ 0), which becomes both the
    /// log time and the publish time, in ns.
    pub fn write<M: LogMessage>(&mut self, t_s: f64, message: &M) -> Result<()> {
        self.write_at(log_time_ns(t_s)?, message)
    }

    /// Logs `message` at log time `time_ns` (ns of simulated time).
    pub fn write_at<M: LogMessage>(&mut self, time_ns: u64, message: &M) -> Result<()> {
        message
            .write_json(&mut self.batch.data)
            .map_err(|e| failed(&self.temporary, e))?;
        let k = M::TOPIC.index();
        let header = MessageHeader {
            channel_id: self.channels[k],
            sequence: self.sequence[k],
            log_time: time_ns,
            publish_time: time_ns,
        };
        self.batch.headers.push((header, self.batch.data.len()));
        self.sequence[k] = self.sequence[k].wrapping_add(1);
        self.messages += 1;
        if self.batch.data.len() >= BATCH_BYTES {
            self.send()?;
        }
        Ok(())
    }

    /// Messages written so far.
    pub fn messages(&self) -> u64 {
        self.messages
    }

    /// The file being written (`NAME.mcap.tmp`).
    pub fn temporary(&self) -> &Path {
        &self.temporary
    }

    /// The name the log will have when finished (`NAME.mcap`).
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Writes the summary, indexes and footer, flushes the file to disk and renames it to its
    /// final name; returns that name.
    pub fn finish(mut self) -> Result<PathBuf> {
        if !self.batch.headers.is_empty() {
            self.send()?;
        }
        self.join()?;
        std::fs::rename(&self.temporary, &self.path).map_err(|source| Error::Write {
            file: self.path.clone(),
            source,
        })?;
        Ok(self.path.clone())
    }
}

impl Drop for McapLog {
    /// An unfinished log stops its writer thread and stays `NAME.mcap.tmp`.
    fn drop(&mut self) {
        let _ = self.join();
    }
}

/// The writer thread: writes every batch received, then the summary, indexes and footer, and
/// flushes the file to disk.
fn write_batches(
    mut writer: Writer<BufWriter<File>>,
    batches: Receiver<Batch>,
    file: &Path,
) -> Result<()> {
    for batch in batches {
        let mut start = 0;
        for (header, end) in &batch.headers {
            writer
                .write_to_known_channel(header, &batch.data[start..*end])
                .map_err(|e| failed(file, e))?;
            start = *end;
        }
    }
    writer.finish().map_err(|e| failed(file, e))?;
    let out = writer
        .into_inner()
        .into_inner()
        .map_err(|e| failed(file, e.error()))?;
    out.sync_all().map_err(|source| Error::Write {
        file: file.to_path_buf(),
        source,
    })
}
