/* Reading text files for the line-oriented readers (private): the whole file into memory, and
 * the small pieces every reader needs (messages with the line, blanks, numbers). */
#ifndef FREEBOARD_TEXTFILE_H
#define FREEBOARD_TEXTFILE_H

#include <stdarg.h>
#include <stddef.h>

#include <freeboard/status.h>

/* Reads the file whole into a new zero-terminated buffer (the caller frees it), without a
 * UTF-8 byte-order mark at its start; *length gets its size without the terminator. FB_ERR_IO
 * ("cannot open 'path': reason" or "cannot read 'path': reason") or FB_ERR_NOMEM with the message
 * in msg (may be NULL). `absent` (may be NULL) is set to 1 when the file does not exist, else 0. */
fbStatus fb_text_read_file(const char* path, char** text, size_t* length, int* absent, char* msg,
                           size_t msg_size);

/* A private zero-terminated copy of text[0..length) for a parser that cuts fields in place (the
 * caller frees it); NULL when out of memory, with "name: out of memory" in msg (may be NULL). */
char* fb_text_copy(const char* text, size_t length, const char* name, char* msg, size_t msg_size);

/* Writes "name:line: sentence" (or "name: sentence" for line 0) into msg (may be NULL) and
 * returns `status`. */
#if defined(__GNUC__)
__attribute__((format(printf, 6, 7)))
#endif
fbStatus
fb_text_fail(char* msg, size_t msg_size, fbStatus status, const char* name, long line,
             const char* fmt, ...);

/* As fb_text_fail with a va_list. */
fbStatus fb_text_vfail(char* msg, size_t msg_size, fbStatus status, const char* name, long line,
                       const char* fmt, va_list args);

/* 1 for the blanks trimmed around fields (space, tab, CR). */
int fb_text_is_blank(char c);

/* Trims blanks at both ends of [*begin, *end). */
void fb_text_trim(char** begin, char** end);

/* FB_OK when `text` is empty or ends with an end of line; else FB_ERR_PARSE with "NAME:LINE:
 * the last line has no end of line: the file looks cut (add one if it is complete)". A table
 * cut mid-number ("0.5,1.2" of "0.5,1.25") would otherwise be read as whole. */
fbStatus fb_text_check_end(const char* text, size_t length, const char* name, char* msg,
                           size_t msg_size);

/* 1 when the `length` characters at `text` are a decimal number: [+-] digits [. digits]
 * [e [+-] digits] (a point with digits on at least one side). Not hexadecimal ("0x1", which
 * strtod reads), not "inf" or "nan", no blanks: what every reader calls a number. */
int fb_text_decimal(const char* text, size_t length);

/* Parses [begin, end) (trimmed, inside a zero-terminated buffer) as one finite decimal number
 * (fb_text_decimal). Returns 0 unless the whole field is one. */
int fb_text_number(const char* begin, const char* end, double* value);

/* Most characters of a field quoted in a message. */
#define FB_TEXT_QUOTE_MAX 40

/* Length of [begin, end) quoted in a message (at most FB_TEXT_QUOTE_MAX) and the "..." that
 * marks a cut ("" when whole). */
int fb_text_quote_length(const char* begin, const char* end);
const char* fb_text_ellipsis(const char* begin, const char* end);

/* A text read line by line (the force and motion readers): the copy, the cursor and where
 * messages go. */
typedef struct fbTextParser {
    char* text;       /* zero-terminated private copy */
    char* end;        /* text + length */
    char* next;       /* start of the next unread line */
    long line_no;     /* 1-based number of the line last read */
    const char* name; /* file name for messages */
    char* msg;        /* message buffer, may be NULL */
    size_t msg_size;
} fbTextParser;

/* Writes "name:line: sentence" (or "name: sentence" for line 0) into the parser's message
 * buffer and returns `status`. */
#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
fbStatus
fb_text_parser_fail(const fbTextParser* p, fbStatus status, long line_no, const char* fmt, ...);

/* Length of a UTF-8 byte-order mark at the start of `text` (3), else 0: files saved as Excel's
 * "CSV UTF-8" begin with one. Every reader skips it (fb_text_read_file drops it). */
size_t fb_text_bom(const char* text, size_t length);

/* 1 when the line [begin, end) has semicolons and no comma: a CSV saved with ';' as separator. */
int fb_text_semicolons(const char* begin, const char* end);

/* The sentence for such a header. */
#define FB_TEXT_SEMICOLON_HINT                                                                     \
    "semicolons: the fields are separated by ';', and freeboard reads comma-separated values "     \
    "with a '.' decimal point (save the file with ',' as separator and '.' as decimal point)"

/* The candidate closest to `typed` by edit distance ignoring case (insertions, deletions,
 * substitutions, swaps of neighbours) if it is reasonably close (about one edit in three
 * letters, at most 3), else NULL: the "did you mean" of the case loader and the readers. */
const char* fb_text_suggest(const char* typed, const char* const* candidates, int count);

#endif
