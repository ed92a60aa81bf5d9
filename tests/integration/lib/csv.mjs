// An RFC 4180 CSV parser, strict: records end with CRLF or LF, fields may be quoted ("" is a
// quote inside quotes; quoted fields may hold commas and line breaks), a quote inside an
// unquoted field or an unterminated quoted field is an error. A final line break ends the last
// record (it does not start an empty one). Returns an array of records (arrays of strings).
export function parseCsv(text) {
  const records = [];
  let record = [];
  let field = '';
  let i = 0;
  let quoted = false; // inside a quoted field
  let wasQuoted = false; // the current field was quoted (only a separator may follow its end)
  let fieldStarted = false;
  const n = text.length;
  const endField = () => {
    record.push(field);
    field = '';
    wasQuoted = false;
    fieldStarted = false;
  };
  const endRecord = () => {
    endField();
    records.push(record);
    record = [];
  };
  while (i < n) {
    const c = text[i];
    if (quoted) {
      if (c === '"') {
        if (text[i + 1] === '"') {
          field += '"';
          i += 2;
          continue;
        }
        quoted = false;
        wasQuoted = true;
        i += 1;
        continue;
      }
      field += c;
      i += 1;
      continue;
    }
    if (c === ',') {
      endField();
      fieldStarted = true; // a field follows, even if empty
      i += 1;
    } else if (c === '\r' && text[i + 1] === '\n') {
      endRecord();
      i += 2;
    } else if (c === '\n') {
      endRecord();
      i += 1;
    } else if (c === '"') {
      if (field.length > 0 || wasQuoted) throw new SyntaxError(`CSV: quote inside an unquoted field at offset ${i}`);
      quoted = true;
      fieldStarted = true;
      i += 1;
    } else {
      if (wasQuoted) throw new SyntaxError(`CSV: character after a closing quote at offset ${i}`);
      if (c === '\r') throw new SyntaxError(`CSV: bare CR at offset ${i}`);
      field += c;
      fieldStarted = true;
      i += 1;
    }
  }
  if (quoted) throw new SyntaxError('CSV: unterminated quoted field');
  if (fieldStarted || field.length > 0 || record.length > 0 || wasQuoted) endRecord();
  return records;
}

// Header + rows -> array of objects; checks every row has the header's width.
export function csvObjects(text) {
  const [header, ...rows] = parseCsv(text);
  if (!header) throw new SyntaxError('CSV: no header row');
  rows.forEach((r, k) => {
    if (r.length !== header.length)
      throw new SyntaxError(`CSV: row ${k + 1} has ${r.length} fields, the header ${header.length}`);
  });
  return { header, rows, objects: rows.map((r) => Object.fromEntries(header.map((h, j) => [h, r[j]]))) };
}
