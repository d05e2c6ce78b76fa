/* Prints the Soma pieces as libkin has them, one line per piece:
 * "LETTER x y z x y z ...". tests/scenegen checks that the Python tools,
 * which read common/soma/soma.c as text, see the same cells. */
#include "soma/soma.h"

#include <stdio.h>

int main(void)
{
    for (int i = 0; i < SOMA_NUM_PIECES; i++) {
        const soma_piece_t *p = &SOMA_PIECES[i];
        printf("%c", p->name);
        for (int k = 0; k < p->num_cells; k++)
            printf(" %d %d %d", p->cells[k][0], p->cells[k][1], p->cells[k][2]);
        printf("\n");
    }
    return 0;
}
