// adc_parallel_rx: parallel ADC word captured on the rising edge of data-ready.
//
// drdy and data are raw asynchronous pins. drdy passes a 2-flop sync_ff; on the first
// clock its synchronised value is seen high, the word on `data` is registered and
// m_axis_tvalid pulses for one clock with it. data is not synchronised: the ADC holds it
// stable from before drdy rises until at least 4 clocks after, and it is sampled 2 clocks
// after the synchroniser first sees drdy, so the capture flops never see it change.
//
// Timing: drdy rising before edge k -> m_axis_tvalid/m_axis_tdata after edge k+2
// (3 clocks, counting the clock in which drdy rose). drdy must stay high and then low for
// at least 2 clocks each to be seen. No tready: a sample stream cannot stall.
`default_nettype none

module adc_parallel_rx #(
    parameter DW = 24
) (
    input  wire          clk,
    input  wire          rst,
    input  wire          drdy,
    input  wire [DW-1:0] data,
    output reg           m_axis_tvalid,
    output reg  [DW-1:0] m_axis_tdata
);

    wire drdy_s;
    reg  drdy_d;

    sync_ff #(.W(1), .STAGES(2)) u_sync (
        .clk(clk),
        .d  (drdy),
        .q  (drdy_s)
    );

    always @(posedge clk) begin
        drdy_d <= drdy_s;
        if (rst) begin
            m_axis_tvalid <= 1'b0;
            m_axis_tdata  <= {DW{1'b0}};
        end else begin
            m_axis_tvalid <= drdy_s & ~drdy_d;
            if (drdy_s & ~drdy_d)
                m_axis_tdata <= data;
        end
    end

endmodule

`default_nettype wire
