// Reads MCAP files MarkerLabel wrote with the MCAP library Foxglove publishes, and checks each
// message against Foxglove's published JSON Schema for its type. Prints, per file, a JSON object:
// channels (topic, encodings, schema, metadata), the statistics from the summary, and every
// message (channel topic, log and publish time as decimal strings, the decoded JSON, and the
// schema validation's errors). Both readers run: the streaming one (every record, CRCs checked)
// and the indexed one (summary, chunk and message indexes); they must give the same messages.
//
//   node read_mcap.mjs FILE.mcap...
import * as fs from "node:fs";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import zstd from "@foxglove/wasm-zstd";
import Ajv from "ajv";
import * as foxglove from "@foxglove/schemas/jsonschema.js";

await zstd.isLoaded;
const decompressHandlers = { zstd: (buf, size) => zstd.decompress(buf, Number(size)) };
const ajv = new Ajv({ strict: false, allErrors: true });
const published = {
  "foxglove.ImageAnnotations": ajv.compile(foxglove.ImageAnnotations),
  "foxglove.CompressedImage": ajv.compile(foxglove.CompressedImage),
};

// Every object schema's title and required list, to compare a schema with the published one.
function requiredByTitle(schema, out = {}) {
  if (schema && typeof schema === "object") {
    if (schema.title && schema.properties)
      out[schema.title] = { properties: Object.keys(schema.properties).sort(), required: [...(schema.required ?? [])].sort() };
    for (const v of Object.values(schema)) requiredByTitle(v, out);
  }
  return out;
}

// The same object types with the same properties and required ones, whatever the order.
function sameShape(a, b) {
  const keys = (o) => Object.keys(o).sort();
  return JSON.stringify(keys(a)) === JSON.stringify(keys(b)) &&
    keys(a).every((k) => JSON.stringify(a[k]) === JSON.stringify(b[k]));
}

const results = [];
for (const file of process.argv.slice(2)) {
  const bytes = fs.readFileSync(file);
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(bytes);
  const streamed = [];
  for (let r; (r = stream.nextRecord()); ) if (r.type === "Message") streamed.push(r);
  if (!stream.done()) throw new Error(`${file}: the stream reader did not reach the end`);
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  const channels = [...reader.channelsById.values()].map((c) => {
    const schema = reader.schemasById.get(c.schemaId);
    const text = new TextDecoder().decode(schema.data);
    const mine = requiredByTitle(JSON.parse(text));
    const theirs = requiredByTitle(foxglove[schema.name.replace("foxglove.", "")]);
    return {
      id: c.id, topic: c.topic, messageEncoding: c.messageEncoding, metadata: Object.fromEntries(c.metadata),
      schemaName: schema.name, schemaEncoding: schema.encoding,
      schemaMatchesPublished: sameShape(mine, theirs),
    };
  });
  const messages = [];
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    const channel = reader.channelsById.get(m.channelId);
    const schema = reader.schemasById.get(channel.schemaId);
    const data = JSON.parse(new TextDecoder().decode(m.data));
    const validate = published[schema.name];
    const valid = validate(data);
    if (data.data) data.data = { base64Length: data.data.length };
    messages.push({ topic: channel.topic, logTime: m.logTime.toString(), publishTime: m.publishTime.toString(),
                    data, errors: valid ? [] : validate.errors.map((e) => `${e.instancePath} ${e.message}`) });
  }
  results.push({
    file, library: reader.header.library, profile: reader.header.profile, channels,
    statistics: { messageCount: reader.statistics.messageCount.toString(), chunkCount: reader.statistics.chunkCount },
    chunkIndexes: reader.chunkIndexes.length, streamedMessages: streamed.length, messages,
  });
}
process.stdout.write(JSON.stringify(results));
