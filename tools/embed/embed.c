/* embed: writes a file as a C string constant, so schemas/db.sql and the
 * report page's files are compiled into the program and cannot drift from
 * them. usage: embed NAME IN OUT */
#include <stdio.h>

int main(int argc, char **argv)
{
    if (argc != 4) return 2;
    FILE *in = fopen(argv[2], "rb"), *out = fopen(argv[3], "w");
    if (!in || !out) return 1;
    fprintf(out, "/* generated from %s */\nconst char %s[] =\n\"", argv[2], argv[1]);
    int ch;
    while ((ch = fgetc(in)) != EOF) {
        if (ch == '\n') fputs("\\n\"\n\"", out);
        else if (ch == '"' || ch == '\\' || ch == '?') fprintf(out, "\\%c", ch); /* ? : no trigraphs */
        else if (ch < 0x20) fprintf(out, "\\%03o", ch);
        else fputc(ch, out);
    }
    fputs("\";\n", out);
    return fclose(out) != 0 || fclose(in) != 0;
}
