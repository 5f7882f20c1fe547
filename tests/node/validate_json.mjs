// Validates JSON documents against a JSON Schema (draft 2020-12) with Ajv. With --lines, each
// line of each file is validated against the schema's $defs/line. Prints every error with the
// file (and line) it is in; exit code 1 if any document is invalid.
//
//   node validate_json.mjs SCHEMA.json [--lines] FILE...
import * as fs from "node:fs";
import Ajv2020 from "ajv/dist/2020.js";

const [schemaFile, ...rest] = process.argv.slice(2);
const lines = rest[0] === "--lines";
const files = lines ? rest.slice(1) : rest;
const ajv = new Ajv2020({ allErrors: true, strict: true, strictTypes: false, strictRequired: false });
const schema = JSON.parse(fs.readFileSync(schemaFile, "utf8"));
ajv.addSchema(schema);
const validate = ajv.getSchema(lines ? `${schema.$id}#/$defs/line` : schema.$id);
let bad = 0;
const check = (value, where) => {
  if (!validate(value)) {
    ++bad;
    for (const e of validate.errors) console.log(`${where}: ${e.instancePath || "/"} ${e.message} ${JSON.stringify(e.params)}`);
  }
};
for (const file of files) {
  const text = fs.readFileSync(file, "utf8");
  if (lines)
    text.split("\n").forEach((line, i) => line.trim() && check(JSON.parse(line), `${file}:${i + 1}`));
  else
    check(JSON.parse(text), file);
}
console.log(`${files.length} files, ${bad} invalid`);
process.exit(bad ? 1 : 0);
