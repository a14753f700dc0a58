#!/usr/bin/env python3
"""rebuild_mcap_conformance.py SRC_DIR OUT_DIR: the MCAP conformance files rebuilt from their JSON.

Some copies of ../shared/data/mcap_conformance hold Git LFS pointers instead of the .mcap files;
the JSON beside each (every record in file order, chunks expanded, with the variant's features)
is enough to write the file again, byte for byte, following the MCAP specification and the
layout of the conformance generator: one uncompressed chunk (CRC set) holding every Schema,
Channel and Message when the variant has `ch`, written after the attachments and metadata, its
Message Index records after it with `mx`; with `pad` three bytes 01 FF FF after the fields of
every record except Message, Chunk, DataEnd, Footer and the records inside the chunk.

The rebuilt bytes carry the JSON's own data section and summary CRCs (DataEnd, Footer), so a
reader that checks CRCs proves the rebuild exact; and where the shared .mcap is an LFS pointer,
the rebuilt file must have the SHA-256 and size the pointer names (the original file's), else
this script fails: the tests then read exactly the conformance suite's bytes.
Writes OUT_DIR/<case>/<name>.mcap and a copy of the JSON beside it.
"""
import hashlib
import json
import os
import shutil
import struct
import sys
import zlib

PAD = b"\x01\xff\xff"
OP = {"Header": 1, "Footer": 2, "Schema": 3, "Channel": 4, "Message": 5, "Chunk": 6, "MessageIndex": 7,
      "ChunkIndex": 8, "Attachment": 9, "AttachmentIndex": 10, "Statistics": 11, "Metadata": 12,
      "MetadataIndex": 13, "SummaryOffset": 14, "DataEnd": 15}


def s_(text):
    raw = text.encode()
    return struct.pack("<I", len(raw)) + raw


def smap(m):
    body = b"".join(s_(k) + s_(v) for k, v in m.items())
    return struct.pack("<I", len(body)) + body


def idmap(m):
    body = b"".join(struct.pack("<HQ", int(k), int(v)) for k, v in m.items())
    return struct.pack("<I", len(body)) + body


def data_of(values):
    return bytes(int(v) for v in values)


def content(kind, f):
    """The fields of one record as the specification serializes them."""
    u = lambda name: int(f[name])
    if kind == "Header":
        return s_(f["profile"]) + s_(f["library"])
    if kind == "Schema":
        d = data_of(f["data"])
        return struct.pack("<H", u("id")) + s_(f["name"]) + s_(f["encoding"]) + struct.pack("<I", len(d)) + d
    if kind == "Channel":
        return struct.pack("<HH", u("id"), u("schema_id")) + s_(f["topic"]) + s_(f["message_encoding"]) + smap(f["metadata"])
    if kind == "Message":
        return struct.pack("<HIQQ", u("channel_id"), u("sequence"), u("log_time"), u("publish_time")) + data_of(f["data"])
    if kind == "Attachment":
        d = data_of(f["data"])
        body = struct.pack("<QQ", u("log_time"), u("create_time")) + s_(f["name"]) + s_(f["media_type"]) \
            + struct.pack("<Q", len(d)) + d
        return body + struct.pack("<I", zlib.crc32(body))
    if kind == "AttachmentIndex":
        return struct.pack("<QQQQQ", u("offset"), u("length"), u("log_time"), u("create_time"), u("data_size")) \
            + s_(f["name"]) + s_(f["media_type"])
    if kind == "Statistics":
        return struct.pack("<QHIIIIQQ", u("message_count"), u("schema_count"), u("channel_count"), u("attachment_count"),
                           u("metadata_count"), u("chunk_count"), u("message_start_time"), u("message_end_time")) \
            + idmap(f["channel_message_counts"])
    if kind == "Metadata":
        return s_(f["name"]) + smap(f["metadata"])
    if kind == "MetadataIndex":
        return struct.pack("<QQ", u("offset"), u("length")) + s_(f["name"])
    if kind == "ChunkIndex":
        return struct.pack("<QQQQ", u("message_start_time"), u("message_end_time"), u("chunk_start_offset"),
                           u("chunk_length")) + idmap(f["message_index_offsets"]) \
            + struct.pack("<Q", u("message_index_length")) + s_(f["compression"]) \
            + struct.pack("<QQ", u("compressed_size"), u("uncompressed_size"))
    if kind == "SummaryOffset":
        return struct.pack("<BQQ", u("group_opcode"), u("group_start"), u("group_length"))
    if kind == "DataEnd":
        return struct.pack("<I", u("data_section_crc"))
    if kind == "Footer":
        return struct.pack("<QQI", u("summary_start"), u("summary_offset_start"), u("summary_crc"))
    raise ValueError(kind)


def record(kind, f, pad):
    body = content(kind, f)
    if pad and kind not in ("Message", "Chunk", "DataEnd", "Footer"):
        body += PAD
    return struct.pack("<BQ", OP[kind], len(body)) + body


def rebuild(doc):
    features = set(doc["meta"]["variant"]["features"])
    pad, chunked, indexed = "pad" in features, "ch" in features, "mx" in features
    records = [(r["type"], dict((k, v) for k, v in r["fields"])) for r in doc["records"]]
    end = next(i for i, (kind, _) in enumerate(records) if kind == "DataEnd")
    out = bytearray(b"\x89MCAP0\r\n")
    in_chunk = [r for r in records[:end] if r[0] in ("Schema", "Channel", "Message")]
    for kind, f in records[:end]:
        if chunked and kind in ("Schema", "Channel", "Message"):
            continue
        out += record(kind, f, pad)
    if chunked:
        body, index, times = bytearray(), {}, []
        for kind, f in in_chunk:
            if kind == "Message":
                index.setdefault(int(f["channel_id"]), []).append((int(f["log_time"]), len(body)))
                times.append(int(f["log_time"]))
            body += record(kind, f, False)
        chunk = struct.pack("<QQQI", min(times, default=0), max(times, default=0), len(body), zlib.crc32(body)) \
            + s_("") + struct.pack("<Q", len(body)) + body
        out += struct.pack("<BQ", OP["Chunk"], len(chunk)) + chunk
        if indexed:
            for channel, entries in index.items():
                mi = struct.pack("<H", channel) + struct.pack("<I", 16 * len(entries)) \
                    + b"".join(struct.pack("<QQ", t, o) for t, o in entries)
                if pad:
                    mi += PAD
                out += struct.pack("<BQ", OP["MessageIndex"], len(mi)) + mi
    for kind, f in records[end:]:
        out += record(kind, f, pad)
    out += b"\x89MCAP0\r\n"
    return bytes(out)


def lfs_pointer(path):
    """(sha256 hex, size) when `path` is a Git LFS pointer file, else None."""
    try:
        with open(path, "rb") as f:
            head = f.read(512)
    except OSError:
        return None
    if not head.startswith(b"version https://git-lfs"):
        return None
    fields = dict(line.split(" ", 1) for line in head.decode("ascii", "replace").splitlines() if " " in line)
    oid = fields.get("oid", "")
    if not oid.startswith("sha256:") or not fields.get("size", "").strip().isdigit():
        return None
    return oid[len("sha256:"):].strip(), int(fields["size"])


def main():
    src, dst = sys.argv[1], sys.argv[2]
    count = verified = 0
    mismatches = []
    for case in sorted(os.listdir(src)):
        folder = os.path.join(src, case)
        if not os.path.isdir(folder):
            continue
        for name in sorted(os.listdir(folder)):
            if not name.endswith(".json"):
                continue
            with open(os.path.join(folder, name)) as f:
                doc = json.load(f)
            os.makedirs(os.path.join(dst, case), exist_ok=True)
            data = rebuild(doc)
            pointer = lfs_pointer(os.path.join(folder, name[:-5] + ".mcap"))
            if pointer:
                if hashlib.sha256(data).hexdigest() == pointer[0] and len(data) == pointer[1]:
                    verified += 1
                else:
                    mismatches.append(f"{case}/{name[:-5]}.mcap")
            with open(os.path.join(dst, case, name[:-5] + ".mcap"), "wb") as f:
                f.write(data)
            shutil.copyfile(os.path.join(folder, name), os.path.join(dst, case, name))
            count += 1
    print(f"rebuilt {count} conformance files; {verified} have the SHA-256 and size of their LFS pointer")
    if mismatches:
        print("rebuild_mcap_conformance.py: rebuilt bytes differ from the original (LFS pointer) for "
              + ", ".join(mismatches[:10]), file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
