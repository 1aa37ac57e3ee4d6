//! Reading a recording back, whole or cut short.
//!
//! The file is read front to back, never through its summary: a run that was killed has
//! none. Each chunk's CRC is checked before any of its messages is taken, as are the data
//! section's and the summary section's CRCs, so what is returned is exactly what was
//! written. Reading stops at the first record that is incomplete or damaged, keeping
//! everything before it: all the chunks that were complete on disk.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

use mcap::records::Record;
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};

use super::{META_RUN, RecordError};

/// One message of a recording.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Message {
    /// Its channel's topic.
    pub topic: Arc<str>,
    /// Its channel's schema name.
    pub schema: Arc<str>,
    /// Log time, ns of robot time.
    pub log_time: u64,
    /// Publish time, ns.
    pub publish_time: u64,
    /// Sequence number.
    pub sequence: u32,
    /// The JSON payload.
    pub data: Vec<u8>,
}

impl Message {
    /// The payload parsed as JSON (`Null` if it is not JSON).
    pub fn json(&self) -> serde_json::Value {
        serde_json::from_slice(&self.data).unwrap_or(serde_json::Value::Null)
    }
}

/// How a recording's file ends.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum End {
    /// Footer and end magic read, every CRC checked.
    Finalised,
    /// The file stops before its footer: the run was killed, or is still being written.
    Truncated,
    /// A record is damaged (a bad CRC, a malformed record): reading stopped there.
    Damaged(String),
}

/// A recording as read from its file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Recording {
    /// Size of the file, bytes.
    pub size: u64,
    /// The header's profile.
    pub profile: String,
    /// The header's library (the writer's name and version).
    pub library: String,
    /// Metadata records by name.
    pub metadata: BTreeMap<String, BTreeMap<String, String>>,
    /// Messages, in file order.
    pub messages: Vec<Message>,
    /// Topics of the channels, by id.
    pub channels: BTreeMap<u16, String>,
    /// How the file ends (`None` only while reading).
    pub end: Option<End>,
}

impl Recording {
    /// Whether the file was finalised (footer written, CRCs good).
    pub fn finalised(&self) -> bool {
        self.end == Some(End::Finalised)
    }

    /// The messages on `topic`, in order.
    pub fn on<'a>(&'a self, topic: &'a str) -> impl Iterator<Item = &'a Message> + 'a {
        self.messages.iter().filter(move |m| &*m.topic == topic)
    }

    /// The log time of the last message, ns (0 without messages).
    pub fn last_time(&self) -> u64 {
        self.messages.iter().map(|m| m.log_time).max().unwrap_or(0)
    }
}

/// Read the recording at `path`.
pub fn read(path: &Path) -> Result<Recording, RecordError> {
    let p = path.display().to_string();
    let data = std::fs::read(path).map_err(|e| RecordError::Open {
        path: p.clone(),
        message: match e.kind() {
            std::io::ErrorKind::NotFound => "no such file".into(),
            std::io::ErrorKind::IsADirectory => "a directory, not a file".into(),
            _ => e.to_string(),
        },
    })?;
    read_bytes(&p, &data)
}

/// Read a recording from its bytes; `path` names it in errors.
pub fn read_bytes(path: &str, data: &[u8]) -> Result<Recording, RecordError> {
    if data.is_empty() {
        return Err(RecordError::Empty { path: path.into() });
    }
    if !data.starts_with(mcap::MAGIC) {
        let why = if mcap::MAGIC.starts_with(data) {
            "it ends inside the MCAP magic bytes".to_string()
        } else {
            "it does not start with the MCAP magic bytes".to_string()
        };
        return Err(RecordError::NotMcap {
            path: path.into(),
            why,
        });
    }
    let options = LinearReaderOptions::default()
        .with_prevalidate_chunk_crcs(true)
        .with_validate_data_section_crc(true)
        .with_validate_summary_section_crc(true)
        .with_record_length_limit(data.len());
    let mut reader = LinearReader::new_with_options(options);
    let mut rest = data;
    let mut rec = Recording {
        size: data.len() as u64,
        ..Recording::default()
    };
    let mut schemas: BTreeMap<u16, Arc<str>> = BTreeMap::new();
    let mut channels: BTreeMap<u16, (Arc<str>, Arc<str>)> = BTreeMap::new();
    let mut past_data_end = false;
    let mut records = 0usize;
    let end = loop {
        let event = match reader.next_event() {
            None => break End::Finalised,
            Some(Ok(e)) => e,
            Some(Err(mcap::McapError::UnexpectedEof)) => break End::Truncated,
            Some(Err(e)) => break End::Damaged(e.to_string()),
        };
        let (opcode, body) = match event {
            LinearReadEvent::ReadRequest(need) => {
                let n = need.min(rest.len());
                reader.insert(n).copy_from_slice(&rest[..n]);
                reader.notify_read(n);
                rest = &rest[n..];
                continue;
            }
            LinearReadEvent::Record { opcode, data } => (opcode, data),
        };
        let record = match mcap::parse_record(opcode, body) {
            Ok(r) => r,
            Err(e) => break End::Damaged(e.to_string()),
        };
        records += 1;
        if records == 1 && !matches!(record, Record::Header(_)) {
            return Err(RecordError::NotMcap {
                path: path.into(),
                why: "its first record is not a header".into(),
            });
        }
        match record {
            Record::Header(h) => {
                rec.profile = h.profile;
                rec.library = h.library;
            }
            // The summary section repeats schemas and channels: the first ones count.
            _ if past_data_end => {}
            Record::Schema { header, .. } => {
                schemas.insert(header.id, header.name.as_str().into());
            }
            Record::Channel(c) => {
                let schema = schemas
                    .get(&c.schema_id)
                    .cloned()
                    .unwrap_or_else(|| "".into());
                rec.channels.insert(c.id, c.topic.clone());
                channels.insert(c.id, (c.topic.as_str().into(), schema));
            }
            Record::Message { header, data } => {
                let Some((topic, schema)) = channels.get(&header.channel_id) else {
                    break End::Damaged(format!(
                        "a message on channel {} before that channel",
                        header.channel_id
                    ));
                };
                rec.messages.push(Message {
                    topic: topic.clone(),
                    schema: schema.clone(),
                    log_time: header.log_time,
                    publish_time: header.publish_time,
                    sequence: header.sequence,
                    data: data.into_owned(),
                });
            }
            Record::Metadata(m) => {
                rec.metadata.insert(m.name, m.metadata);
            }
            Record::DataEnd(_) => past_data_end = true,
            _ => {}
        }
    };
    if !rec.metadata.contains_key(META_RUN) {
        let why = if end == End::Finalised {
            format!("it has no `{META_RUN}` metadata")
        } else {
            format!("it ends before its `{META_RUN}` metadata")
        };
        return Err(RecordError::NotRecording {
            path: path.into(),
            why,
        });
    }
    rec.end = Some(end);
    Ok(rec)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_foreign_and_magic_only_files_are_refused_with_the_reason() {
        let e = read_bytes("x.mcap", b"").unwrap_err();
        assert!(matches!(e, RecordError::Empty { .. }), "{e}");
        let e = read_bytes("x.mcap", b"Scenario(site: LowerLeg)").unwrap_err();
        assert!(e.to_string().contains("not an MCAP file"), "{e}");
        assert!(e.to_string().contains("x.mcap"), "{e}");
        let e = read_bytes("x.mcap", &mcap::MAGIC[..4]).unwrap_err();
        assert!(e.to_string().contains("magic"), "{e}");
        let e = read_bytes("x.mcap", mcap::MAGIC).unwrap_err();
        assert!(matches!(e, RecordError::NotRecording { .. }), "{e}");
    }

    #[test]
    fn a_missing_file_is_named_with_what_was_expected() {
        let e = read(Path::new("/nonexistent/run.mcap"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("/nonexistent/run.mcap"), "{e}");
        assert!(e.contains("no such file"), "{e}");
        assert!(e.contains("expected a run recording"), "{e}");
    }
}
